#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/foundation.h"
#include "common/film_lut.h"

// What the render pass will do with the film tables, for a test to compare with the CPU lookup.
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform sampler2D highlight_lut;
layout(set = 0, binding = 1) uniform sampler2D environment_lut;
layout(set = 0, binding = 2) readonly buffer Queries { vec4 queries[]; };  // thickness, cos, lod, -
layout(set = 0, binding = 3) writeonly buffer Results { vec4 results[]; }; // highlight, environment
layout(push_constant) uniform Push { SampleFilmLutPush pc; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    vec4 q = queries[i];
    vec2 uv = filmLutUv(q.x, q.y, pc.lut_info);
    results[2 * i] = textureLod(highlight_lut, uv, q.z);
    results[2 * i + 1] = textureLod(environment_lut, uv, q.z);
}
