#version 450
#extension GL_GOOGLE_include_directive : require
// Every ghost cell from its sources (transformed vector components), in place.
#include "bindings.h"
void main() {
    uint k = flatInvocation();
    if (k >= pc.mode) return; // mode: number of ghost entries
    GhostEntry e = loadGhostEntry(k);
    state_in[e.ghost] = ghostValue(e);
}
