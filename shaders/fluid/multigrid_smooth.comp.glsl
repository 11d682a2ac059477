#version 450
#extension GL_GOOGLE_include_directive : require
// One damped Jacobi sweep over a level, pressure -> pressure_out.
#define BUBBLE_MULTIGRID
#include "bindings.h"
void main() {
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        MultigridItem item = stripItem(r);
        if (item.count == 0u) continue;
        float sum = 0.0;
        for (uint s = 0u; s < item.count; ++s) sum += multigridSmooth(mg.n, mg.omega, multigridSource(item, s));
        pressure_out[item.target] = sum / float(item.count);
    }
}
