#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"

// Exposure and a filmic curve (Narkowicz's fit of ACES) from the HDR target to display values.
layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(push_constant) uniform Push { TonemapPush pc; };
layout(location = 0) out vec4 color;

// Over a transparent background the target holds premultiplied radiance: the curve maps the
// colour itself, and the output keeps straight alpha (as PNG stores it).
void main() {
    vec4 premultiplied = texelFetch(hdr, ivec2(gl_FragCoord.xy), 0); // the same size: no filtering
    float alpha = clamp(premultiplied.a, 0.0, 1.0);
    vec3 x = (alpha > 0.0 ? premultiplied.rgb / alpha : vec3(0.0)) * pc.exposure;
    vec3 mapped = pc.mode == 0u ? clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0)
                                : clamp(x, 0.0, 1.0);
    color = vec4(mapped, alpha);
}
