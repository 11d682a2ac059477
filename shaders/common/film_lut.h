// The film lookup tables' layout, shared by the C++ bake and the GLSL that samples them.
// Texel (i, j) of a layer holds thickness i / (W - 1) * max_thickness and cos(theta) j / (H - 1),
// so both ends are exact. The images carry mip chains for prefiltering along thickness.
#ifndef BUBBLE_COMMON_FILM_LUT_H
#define BUBBLE_COMMON_FILM_LUT_H
#include "gpu_types.h"

BUBBLE_GPU_BEGIN

// info = (W, H, max_thickness_nm, unused)
BUBBLE_INLINE vec2 filmLutUv(float thickness_nm, float cos_theta, vec4 info) {
    float u = clamp(thickness_nm / info.z, 0.0f, 1.0f) * (info.x - 1.0f) + 0.5f;
    float v = clamp(cos_theta, 0.0f, 1.0f) * (info.y - 1.0f) + 0.5f;
    return vec2(u / info.x, v / info.y);
}

BUBBLE_GPU_END
#endif
