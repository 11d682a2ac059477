#version 450
#extension GL_GOOGLE_include_directive : require
// The Poisson right-hand side b = -(net face flux) / N, and per workgroup |b|^2 and the
// residual |b - A p|^2 of the first guess (the last step's pressure, its ghosts filled).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    vec2 squares = vec2(0.0);
    if (i >= 0) {
        float b = -netFlux(pc.n, i) / float(pc.n);
        rhs[i] = b;
        float r = b - laplacianForm(pc.n, i, 0);
        squares = vec2(b * b, r * r);
    }
    reduceToPartials(squares);
}
