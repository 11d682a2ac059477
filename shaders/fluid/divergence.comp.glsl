#version 450
#extension GL_GOOGLE_include_directive : require
// The Poisson right-hand side b = -(net face flux) / N, and per workgroup |b|^2 and the
// residual |b - A p|^2 of the first guess (the last step's pressure, its ghosts filled).
#include "bindings.h"
void main() {
    vec2 squares = vec2(0.0);
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        if (i < 0) continue;
        float b = -netFlux(pc.n, i) / float(pc.n);
        rhs[i] = b;
        float residual = b - applyLaplacianForm(pc.n, i);
        squares += vec2(b * b, residual * residual);
    }
    reduceToPartials(squares);
}
