#version 450
#extension GL_GOOGLE_include_directive : require
// What the renderer draws while the film bursts: the film's state for its shader, every cell
// (ghosts included), then each cell's droplet.
#include "bindings.h"
void main() {
    uint i = flatInvocation();
    if (i >= pc.mode) return; // mode: number of cells
    drawn[i] = burstDrawn(pc, int(i));
    drawn[pc.mode + i] = burstDroplet(pc, int(i));
}
