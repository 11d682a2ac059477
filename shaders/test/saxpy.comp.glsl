#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/foundation.h"

layout(local_size_x = BUBBLE_SAXPY_WORKGROUP) in;
layout(set = 0, binding = 0) readonly buffer X { float x[]; };
layout(set = 0, binding = 1) readonly buffer Y { float y[]; };
layout(set = 0, binding = 2) writeonly buffer Out { float result[]; };
layout(push_constant) uniform Push { SaxpyPush pc; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < pc.count) result[i] = pc.a * x[i] + y[i];
}
