#version 450
#extension GL_GOOGLE_include_directive : require
// Semi-Lagrangian advection of velocity, thickness and dye, across pid edges.
#include "bindings.h"
void main() {
    uint k = gl_GlobalInvocationID.x;
    int i = interiorIndex(k);
    if (i < 0) return;
    uint per_patch = pc.n * pc.n, r = k % per_patch;
    state_out[i] = advect(pc.n, pc.dt, int(k / per_patch), int(r % pc.n), int(r / pc.n));
}
