// The debug views' colour map, for the film's shader and the legend the host draws under a
// frame: Green's cubehelix (2011), whose brightness rises monotonically from black to white
// while its hue turns, so a thickness never wraps round to a colour it had lower down.
#ifndef BUBBLE_COMMON_COLORMAP_H
#define BUBBLE_COMMON_COLORMAP_H
#include "gpu_types.h"

BUBBLE_GPU_BEGIN
#ifdef __cplusplus
using glm::cos;
using glm::sin;
#endif

// t in [0, 1] (clamped): start colour 0.5, -1.5 rotations, hue 1.2, linear brightness.
BUBBLE_INLINE vec3 cubehelix(float t) {
    t = clamp(t, 0.0f, 1.0f);
    float angle = 6.2831853f * (0.5f / 3.0f + 1.0f - 1.5f * t);
    float amplitude = 1.2f * t * (1.0f - t) * 0.5f;
    float c = cos(angle), s = sin(angle);
    return clamp(vec3(t + amplitude * (-0.14861f * c + 1.78277f * s), t + amplitude * (-0.29227f * c - 0.90649f * s),
                      t + amplitude * (1.97294f * c)),
                 vec3(0.0f), vec3(1.0f));
}

BUBBLE_GPU_END

#endif // BUBBLE_COMMON_COLORMAP_H
