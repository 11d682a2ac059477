#version 450
#extension GL_GOOGLE_include_directive : require
// Face fluxes minus the pressure flux, averaged back to the cells.
#include "bindings.h"
void main() {
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        ivec3 c = interiorCoords(r);
        if (i >= 0) state_out[i] = subtractGradient(pc.n, c.x, c.y, c.z);
    }
}
