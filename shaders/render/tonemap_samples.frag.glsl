#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"
#include "tonemap.h"

// The tone map straight from the multisampled target, over the film's bounds of a display
// frame: the mean of a pixel's samples, rounded to the target's half floats as the resolve into
// the HDR target would leave it, then tonemap.frag's curve: no resolve pass, and no write of
// the resolved target, for a display frame.
layout(constant_id = 0) const int kSamples = 4;
layout(set = 0, binding = 0) uniform sampler2DMS hdr_samples;
layout(push_constant) uniform Push { TonemapPush pc; };
layout(location = 0) out vec4 color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 sum = vec4(0.0);
    for (int s = 0; s < kSamples; ++s) sum += texelFetch(hdr_samples, p, s);
    vec4 mean = sum / float(kSamples);
    color = toneMapped(vec4(unpackHalf2x16(packHalf2x16(mean.xy)), unpackHalf2x16(packHalf2x16(mean.zw))), pc);
}
