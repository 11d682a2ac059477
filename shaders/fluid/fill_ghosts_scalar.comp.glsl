#version 450
#extension GL_GOOGLE_include_directive : require
// Every ghost cell of the pressure from its sources (a scalar: no transform), in place.
#include "bindings.h"
void main() {
    uint k = flatInvocation();
    if (k >= pc.mode) return;
    GhostEntry e = loadGhostEntry(k);
    pressure[e.ghost] = ghostScalar(e);
}
