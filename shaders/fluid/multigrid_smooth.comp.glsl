#version 450
#extension GL_GOOGLE_include_directive : require
// One damped Jacobi sweep over a level, pressure -> pressure_out.
#define BUBBLE_MULTIGRID
#include "bindings.h"
void main() {
    MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
    if (item.count == 0u) return;
    float sum = 0.0;
    for (uint s = 0u; s < item.count; ++s) sum += multigridSmooth(mg.n, mg.omega, multigridSource(item, s));
    pressure_out[item.target] = sum / float(item.count);
}
