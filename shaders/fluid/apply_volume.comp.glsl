#version 450
#extension GL_GOOGLE_include_directive : require
// Thickness times the volume correction, then evaporation (coefficient, nm/s), never negative.
#include "bindings.h"
void main() {
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        if (i < 0) continue;
        vec4 s = state_in[i];
        s.z = max(s.z * control.scale - pc.coefficient * pc.dt, 0.0);
        state_in[i] = s;
    }
}
