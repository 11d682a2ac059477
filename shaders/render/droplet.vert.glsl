#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"

// A droplet as a square facing the camera, its corner k of the two triangles from the vertex
// number; none (a degenerate square) where the cell holds no droplet.
layout(set = 0, binding = 0) readonly buffer State { vec4 state[]; };
layout(push_constant) uniform Push { DropletPush pc; };
layout(location = 0) out vec3 centre;
layout(location = 1) out vec3 offset; // from the centre in world units, in the square's plane
layout(location = 2) out float radius;

void main() {
    vec4 droplet = state[pc.first + uint(gl_InstanceIndex)];
    const vec2 corners[6] = vec2[6](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));
    vec2 corner = corners[gl_VertexIndex % 6];
    centre = droplet.xyz;
    vec3 to_eye = pc.camera.xyz - centre;
    // Drawn a pixel across at least, so the smallest droplets still show.
    radius = droplet.w <= 0.0 ? 0.0 : max(droplet.w, pc.camera.w * length(to_eye));
    vec3 forward = normalize(to_eye);
    vec3 right = normalize(cross(abs(forward.y) < 0.99 ? vec3(0, 1, 0) : vec3(1, 0, 0), forward));
    vec3 up = cross(forward, right);
    offset = radius * (corner.x * right + corner.y * up);
    gl_Position = pc.view_proj * vec4(centre + offset, 1.0);
}
