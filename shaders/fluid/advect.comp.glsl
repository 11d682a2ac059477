#version 450
#extension GL_GOOGLE_include_directive : require
// Semi-Lagrangian advection of velocity, thickness and dye, across patch edges.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    ivec3 c = interiorCoords();
    state_out[i] = advect(pc.n, pc.dt, c.x, c.y, c.z);
}
