#version 450
#extension GL_GOOGLE_include_directive : require
// Starts the front where the film ruptures or where it was poked; counts the cells.
#include "bindings.h"
void main() {
    ivec3 c;
    if (!interiorCell(c)) return;
    int i = fluidIndex(pc.n, c.x, c.y, c.z);
    vec4 b = burstSeed(pc, i);
    burst_out[i] = b;
    if (b.x < loadBurst(i).x) atomicAdd(counts.seeded, 1u);
}
