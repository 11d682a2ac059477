#version 450
#extension GL_GOOGLE_include_directive : require
// MacCormack correction: original (binding 0), forward step (16), forward-then-back (17); then
// the forces.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i >= 0) state_out[i] = addForces(pc, maccormackCorrect(pc.n, i), i);
}
