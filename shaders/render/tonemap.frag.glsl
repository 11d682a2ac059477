#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"

// Exposure and a filmic curve (Narkowicz's fit of ACES) from the HDR target to display values.
layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(push_constant) uniform Push { TonemapPush pc; };
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;

void main() {
    vec3 x = texture(hdr, uv).rgb * pc.exposure;
    vec3 mapped = pc.mode == 0u ? clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0)
                                : clamp(x, 0.0, 1.0);
    color = vec4(mapped, 1.0);
}
