#version 450
#extension GL_GOOGLE_include_directive : require
// MacCormack correction of every plane: original (state_in), forward step (state_b),
// forward-then-back (state_c); then the forces on the velocity (mode as advect.comp's).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    state_out[i] = forcesOn(forcesPush(), constants.film, maccormackCorrect(pc.n, i), i);
    for (uint k = 1u; k < BUBBLE_STATE_PLANES; ++k) {
        int offset = statePlaneOffset(pc.n, pc.patches, k);
        state_out[i + offset] = maccormackCorrect(pc.n, i + offset);
    }
}
