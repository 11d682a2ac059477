#version 450
#extension GL_GOOGLE_include_directive : require
// Counts one pressure iteration (dispatched indirectly: nothing once converged).
#include "bindings.h"
void main() {
    if (gl_GlobalInvocationID.x == 0u) control.iterations += 1u;
}
