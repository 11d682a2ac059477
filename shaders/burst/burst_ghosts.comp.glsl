#version 450
#extension GL_GOOGLE_include_directive : require
// The burst record's ghost cells from their sources, in place (in and out bind one buffer: the
// pass reads interior cells and writes ghosts).
#include "bindings.h"
void main() {
    uint k = flatInvocation();
    if (k >= pc.mode) return; // mode: number of ghost entries
    GhostEntry e = loadGhostEntry(k);
    burst_out[int(e.ghost)] = burstGhostValue(e);
}
