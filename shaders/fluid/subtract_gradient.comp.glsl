#version 450
#extension GL_GOOGLE_include_directive : require
// Face fluxes minus the pressure flux, averaged back to the cells.
#include "bindings.h"
void main() {
    uint k = gl_GlobalInvocationID.x;
    int i = interiorIndex(k);
    if (i < 0) return;
    uint per_patch = pc.n * pc.n, r = k % per_patch;
    state_out[i] = subtractGradient(pc.n, int(k / per_patch), int(r % pc.n), int(r / pc.n));
}
