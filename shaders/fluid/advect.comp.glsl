#version 450
#extension GL_GOOGLE_include_directive : require
// Semi-Lagrangian advection of velocity, thickness and dye, across patch edges.
#include "bindings.h"
void main() {
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        ivec3 c = interiorCoords(r);
        if (i >= 0) state_out[i] = advect(pc.n, pc.dt, c.x, c.y, c.z);
    }
}
