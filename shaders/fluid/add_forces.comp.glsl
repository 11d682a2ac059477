#version 450
#extension GL_GOOGLE_include_directive : require
// Stirring splats and the thickness-dependent gravity force, in place.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i >= 0) state_in[i] = addForces(pc, i);
}
