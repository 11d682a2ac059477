#version 450
#extension GL_GOOGLE_include_directive : require
// The coarsest level solved by `sweeps` (odd) Jacobi sweeps in one workgroup, starting from
// pressure_out (the restriction's result) and ending in pressure; then counts the V-cycle.
#define BUBBLE_MULTIGRID
#define BUBBLE_MULTIGRID_COARSEST
#include "bindings.h"
void main() {
    uint per_patch = mg.n * multigridRows(mg.n);
    for (uint sweep = 0u; sweep < mg.sweeps; ++sweep) {
        mg_flip = (sweep & 1u) == 0u; // even sweeps read pressure_out
        for (uint k = gl_LocalInvocationIndex; k < per_patch * mg.patches; k += BUBBLE_FLUID_WORKGROUP) {
            uint r = k % per_patch;
            MultigridItem item = multigridItem(mg, r % mg.n, r / mg.n, k / per_patch);
            if (item.count == 0u) continue;
            float sum = 0.0;
            for (uint s = 0u; s < item.count; ++s) sum += multigridSmooth(mg.n, mg.omega, multigridSource(item, s));
            float value = sum / float(item.count);
            if (mg_flip) pressure[item.target] = value;
            else pressure_out[item.target] = value;
        }
        memoryBarrierBuffer();
        barrier();
    }
    if (gl_LocalInvocationIndex == 0u) control.iterations += 1u;
}
