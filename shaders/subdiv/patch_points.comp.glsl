#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/subdiv.h"

// The limit surface's patch points from the cage's control points: each point a fixed weighted
// sum of cage points (LimitSurface::patchPointStencils), so a moved cage needs no host work but
// its upload, and the patch table stays.
layout(local_size_x = BUBBLE_LIMIT_WORKGROUP) in;
layout(set = 0, binding = 0) readonly buffer Offsets { uint offsets[]; }; // point count + 1
layout(set = 0, binding = 1) readonly buffer Sources { uint sources[]; };
layout(set = 0, binding = 2) readonly buffer Weights { float weights[]; };
layout(set = 0, binding = 3) readonly buffer Cage { vec4 cage[]; };
layout(set = 0, binding = 4) writeonly buffer Points { vec4 points[]; };
layout(push_constant) uniform Push { PatchPointsPush pc; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.point_count) return;
    vec3 p = vec3(0.0);
    for (uint k = offsets[i]; k < offsets[i + 1]; ++k) p += weights[k] * cage[sources[k]].xyz;
    points[i] = vec4(p, 1.0);
}
