#version 450
#extension GL_GOOGLE_include_directive : require
// The volume correction on what the field table scales with the film's volume (thickness, and
// what is carried in proportion to it), then evaporation of thickness (coefficient, nm/s),
// never negative.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    for (uint k = 0u; k < BUBBLE_STATE_PLANES; ++k) {
        int j = i + statePlaneOffset(pc.n, pc.patches, k);
        vec4 s = state_in[j] * (vec4(1.0) + control.planes[k].volume_scaled * (control.scale - 1.0));
        if (k == 0u) s.z = max(s.z - pc.coefficient * pc.dt, 0.0);
        state_in[j] = s;
    }
}
