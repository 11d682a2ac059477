#version 450
#extension GL_GOOGLE_include_directive : require
// One multigrid pass over a level, pressure -> pressure_out, its ghosts included; a pipeline
// per kind of pass (smooth, restrict or prolong, fluid.h).
#define BUBBLE_MULTIGRID
#include "bindings.h"
layout(constant_id = 0) const uint kPassKind = kMultigridSmooth;
void main() {
    MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
    if (item.count > 0u) pressure_out[item.target] = multigridItemValue(kPassKind, mg, item);
}
