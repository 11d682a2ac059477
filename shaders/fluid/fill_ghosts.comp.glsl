#version 450
#extension GL_GOOGLE_include_directive : require
// Every ghost cell of every plane from its sources (the velocity's components transformed), in
// place.
#include "bindings.h"
void main() {
    uint k = flatInvocation();
    if (k >= pc.mode) return; // mode: number of ghost entries
    GhostEntry e = loadGhostEntry(k);
    for (uint plane = 0u; plane < BUBBLE_STATE_PLANES; ++plane) {
        int offset = statePlaneOffset(pc.n, pc.patches, plane);
        state_in[int(e.ghost) + offset] = ghostValue(e, offset, plane == 0u);
    }
}
