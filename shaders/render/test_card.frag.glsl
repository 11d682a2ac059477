#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/foundation.h"

layout(push_constant) uniform Push { TestCardPush pc; };
layout(location = 0) in vec3 color;
layout(location = 1) in float sky_t;
layout(location = 2) flat in int is_sky;
layout(location = 0) out vec4 out_color;

void main() {
    out_color = is_sky != 0 ? mix(pc.sky_top, pc.sky_bottom, sky_t) : vec4(color, 1.0);
}
