#version 450
#extension GL_GOOGLE_include_directive : require
// Up one level: this level's iterate plus the coarser level's correction (both in pressure),
// into pressure_out.
#define BUBBLE_MULTIGRID
#include "bindings.h"
void main() {
    MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
    if (item.count == 0u) return;
    float sum = 0.0;
    for (uint s = 0u; s < item.count; ++s) {
        int j = multigridSource(item, s);
        sum += FIELD(j) + prolongedCorrection(mg, j);
    }
    pressure_out[item.target] = sum / float(item.count);
}
