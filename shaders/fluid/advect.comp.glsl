#version 450
#extension GL_GOOGLE_include_directive : require
// Semi-Lagrangian advection of velocity, thickness and dye, across patch edges; then the
// forces (mode 1; MacCormack's correction applies them after its last pass instead).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    ivec3 c = interiorCoords();
    vec4 advected = advect(pc.n, pc.dt, c.x, c.y, c.z);
    state_out[i] = pc.mode == 1u ? addForces(forcesPush(), advected, i) : advected;
}
