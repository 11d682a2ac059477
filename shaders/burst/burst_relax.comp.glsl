#version 450
#extension GL_GOOGLE_include_directive : require
// One Jacobi update of the front's arrival time over the interior cells.
#include "bindings.h"
void main() {
    ivec3 c;
    if (!interiorCell(c)) return;
    burst_out[fluidIndex(pc.n, c.x, c.y, c.z)] = burstRelax(pc, c.x, c.y, c.z);
}
