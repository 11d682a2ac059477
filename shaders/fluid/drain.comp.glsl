#version 450
#extension GL_GOOGLE_include_directive : require
// Conservative gravity drainage of thickness (flux ~ h^3), coefficient = kappa.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    ivec3 c = interiorCoords();
    state_out[i] = drain(pc.n, pc.dt, pc.coefficient, c.x, c.y, c.z);
}
