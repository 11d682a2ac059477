#version 450
#extension GL_GOOGLE_include_directive : require
// Stirring splats and the thickness-dependent gravity force, in place.
#include "bindings.h"
void main() {
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        if (i >= 0) state_in[i] = addForces(pc, i);
    }
}
