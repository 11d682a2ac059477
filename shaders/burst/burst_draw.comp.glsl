#version 450
#extension GL_GOOGLE_include_directive : require
// The state the film's shader draws while it bursts, every cell (ghosts included).
#include "bindings.h"
void main() {
    uint i = flatInvocation();
    if (i >= pc.mode) return; // mode: number of cells
    drawn[i] = burstDrawn(pc, int(i));
}
