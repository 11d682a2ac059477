#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"
#include "environment.h"

layout(push_constant) uniform Push { SkyPush pc; };
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;

void main() {
    vec4 far = pc.inverse_view_proj * vec4(uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 radiance = sceneEnvironment(far.xyz / far.w - pc.camera.xyz, pc.sun.xyz, pc.sun.w);
    // A transparent background: nothing behind the film (alpha 0), to go over a plate.
    color = (env.flags & kTransparentBackground) != 0u ? vec4(0.0) : vec4(min(radiance, vec3(kMaxRadiance)), 1.0);
    if ((env.flags & kUnitBackground) != 0u) color = vec4(1.0);
}
