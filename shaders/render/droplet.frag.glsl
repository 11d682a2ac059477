#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"
#include "environment.h"

// A water droplet: a sphere inside its square, reflecting the environment by Fresnel and letting
// it through, bent (a ball lens turns the background over).
layout(set = 0, binding = 0) readonly buffer State { vec4 state[]; };
layout(push_constant) uniform Push { DropletPush pc; };
layout(location = 0) in vec3 centre;
layout(location = 1) in vec3 offset;
layout(location = 2) in float radius;
layout(location = 0) out vec4 radiance;

void main() {
    vec3 view = normalize(pc.camera.xyz - centre);
    float r2 = dot(offset, offset) / max(radius * radius, 1e-30);
    // The environment is looked up before the discard: its filter takes derivatives.
    vec3 n = normalize(offset / max(radius, 1e-30) + view * sqrt(max(1.0 - r2, 0.0)));
    float cos_theta = max(dot(n, view), 0.0);
    float fresnel = 0.02 + 0.98 * pow(1.0 - cos_theta, 5.0);
    vec3 reflected = sceneEnvironment(reflect(-view, n), pc.sun.xyz, pc.sun.w);
    vec3 through = sceneEnvironment(reflect(view, n), pc.sun.xyz, 0.0); // turned over
    if (radius <= 0.0 || r2 > 1.0) discard;
    radiance = vec4(clamp(mix(0.9 * through, reflected, fresnel), vec3(0.0), vec3(kMaxRadiance)), 1.0);
}
