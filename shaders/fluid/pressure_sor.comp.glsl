#version 450
#extension GL_GOOGLE_include_directive : require
// One colour of the 4-colour SOR sweep (mode = colour): cells two apart in x and y.
#include "bindings.h"
void main() {
    uint half_n = pc.n / 2u;
    uint per_patch = half_n * half_n;
    uint k = gl_GlobalInvocationID.x;
    if (k >= per_patch * pc.patches) return;
    uint pid = k / per_patch, r = k % per_patch;
    int x = int(2u * (r % half_n) + (pc.mode & 1u)), y = int(2u * (r / half_n) + (pc.mode >> 1u));
    int i = fluidIndex(pc.n, int(pid), x, y);
    pressure[i] = pressureSor(pc.n, pc.coefficient, x, y, i);
}
