#version 450
#extension GL_GOOGLE_include_directive : require
// Thickness times the volume correction, then evaporation (coefficient, nm/s), never negative.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    vec4 s = state_in[i];
    s.z = max(s.z * control.scale - pc.coefficient * pc.dt, 0.0);
    state_in[i] = s;
}
