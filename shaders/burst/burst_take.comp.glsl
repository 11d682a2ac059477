#version 450
#extension GL_GOOGLE_include_directive : require
// The rim moves on: cells that still hold film take what their passed neighbours gave.
#include "bindings.h"
void main() {
    ivec3 c;
    if (!interiorCell(c)) return;
    burst_out[fluidIndex(pc.n, c.x, c.y, c.z)] = burstTake(pc, c.x, c.y, c.z);
}
