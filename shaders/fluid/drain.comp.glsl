#version 450
#extension GL_GOOGLE_include_directive : require
// Conservative gravity drainage of thickness (flux ~ h^3), coefficient = kappa.
#include "bindings.h"
void main() {
    uint k = gl_GlobalInvocationID.x;
    int i = interiorIndex(k);
    if (i < 0) return;
    uint per_patch = pc.n * pc.n, r = k % per_patch;
    state_out[i] = drain(pc.n, pc.dt, pc.coefficient, int(k / per_patch), int(r % pc.n), int(r / pc.n));
}
