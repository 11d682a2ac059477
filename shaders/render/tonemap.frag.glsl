#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"
#include "tonemap.h"

layout(set = 0, binding = 0) uniform sampler2D hdr;
layout(push_constant) uniform Push { TonemapPush pc; };
layout(location = 0) out vec4 color;

void main() {
    color = toneMapped(texelFetch(hdr, ivec2(gl_FragCoord.xy), 0), pc); // the same size: no filtering
}
