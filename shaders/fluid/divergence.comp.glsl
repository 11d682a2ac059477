#version 450
#extension GL_GOOGLE_include_directive : require
// The Poisson right-hand side b = -(net face flux) / N, and |b|^2 per workgroup.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    float b = 0.0;
    if (i >= 0) {
        b = -netFlux(pc.n, i) / float(pc.n);
        rhs[i] = b;
    }
    reduceToPartials(b * b);
}
