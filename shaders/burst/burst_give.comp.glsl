#version 450
#extension GL_GOOGLE_include_directive : require
// What the cells the front has passed give to the rim ahead of it; counts the cells swept.
#include "bindings.h"
void main() {
    ivec3 c;
    if (!interiorCell(c)) return;
    int i = fluidIndex(pc.n, c.x, c.y, c.z);
    vec4 b = burstGive(pc, c.x, c.y, c.z);
    burst_out[i] = b;
    if (b.w != loadBurst(i).w) atomicAdd(counts.swept, 1u);
}
