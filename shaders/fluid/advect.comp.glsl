#version 450
#extension GL_GOOGLE_include_directive : require
// Semi-Lagrangian advection of every state plane, across patch edges; then the forces on the
// velocity (mode 1: Stam's, 2: the film's; 0: MacCormack's correction applies them after its
// last pass instead).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    ivec3 c = interiorCoords();
    PatchPoint at = advectionSource(pc.n, pc.dt, c.x, c.y, c.z);
    vec4 advected = sampleAt(pc.n, at, 0, true);
    state_out[i] = passMode(pc) != 0u ? forcesOn(forcesPush(), constants.film, advected, i) : advected;
    for (uint k = 1u; k < BUBBLE_STATE_PLANES; ++k) {
        int offset = statePlaneOffset(pc.n, pc.patches, k);
        state_out[i + offset] = sampleAt(pc.n, at, offset, false);
    }
}
