#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"

// The limit surface, tessellated: vertex k of patch p sits at (i, j) / tess; its position and
// derivatives come from the GPU limit evaluation (three vec4 per vertex).
layout(set = 0, binding = 3) uniform samplerBuffer limit;
layout(push_constant) uniform Push { BubblePush pc; };
layout(location = 0) centroid out vec3 world; // centroid: MSAA edge pixels never extrapolate
layout(location = 1) centroid out vec3 normal;
layout(location = 2) centroid out vec2 uv;
layout(location = 3) flat out int patch_id;
layout(location = 4) centroid out vec3 tangent_u; // dP/du, dP/dv: the velocity view in world space
layout(location = 5) centroid out vec3 tangent_v;
layout(set = 0, binding = 6) uniform usamplerBuffer patch_colour;
layout(location = 6) flat out uint colour_index;

void main() {
    uint side = pc.tess + 1u;
    uint k = uint(gl_VertexIndex);
    uint p = k / (side * side), r = k % (side * side);
    vec3 position = texelFetch(limit, int(3u * k)).xyz;
    tangent_u = texelFetch(limit, int(3u * k + 1u)).xyz;
    tangent_v = texelFetch(limit, int(3u * k + 2u)).xyz;
    normal = normalize(cross(tangent_u, tangent_v));
    world = position;
    uv = vec2(float(r % side), float(r / side)) / float(pc.tess);
    patch_id = int(p);
    colour_index = texelFetch(patch_colour, int(p)).x;
    gl_Position = pc.view_proj * vec4(position, 1.0);
}
