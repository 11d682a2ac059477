#version 450
#extension GL_GOOGLE_include_directive : require
// MacCormack correction of every plane: original (state_in, its ghosts filled), forward step
// (state_b), forward-then-back (state_c), limited at the original's departure point; then the
// forces on the velocity (mode as advect.comp's).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    ivec3 c = interiorCoords();
    PatchPoint at = advectionSource(pc.n, pc.dt, c.x, c.y, c.z);
    state_out[i] = forcesOn(forcesPush(), constants.film, maccormackCorrect(pc.n, at, i, 0, true), i);
    for (uint k = 1u; k < BUBBLE_STATE_PLANES; ++k) {
        int offset = statePlaneOffset(pc.n, pc.patches, k);
        state_out[i + offset] = maccormackCorrect(pc.n, at, i, offset, false);
    }
}
