#version 450
#extension GL_GOOGLE_include_directive : require
// Face fluxes minus the pressure flux, averaged back to the cells.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    ivec3 c = interiorCoords();
    state_out[i] = subtractGradient(pc.n, c.x, c.y, c.z);
}
