#version 450
#extension GL_GOOGLE_include_directive : require
// MacCormack correction: original (state_in), forward step (state_b), forward-then-back (state_c); then
// the forces.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i >= 0) state_out[i] = addForces(forcesPush(), maccormackCorrect(pc.n, i), i);
}
