#version 450
#extension GL_GOOGLE_include_directive : require
// The multigrid's right-hand side, and per workgroup |b|^2 and the residual |b - A x|^2 of the
// first guess (its ghosts filled): mode 0, Stam's pressure, b = -(net face flux) / N; mode 1,
// the film's surfactant change (filmRhs).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    vec2 squares = vec2(0.0);
    if (i >= 0) {
        float b = pc.mode == 1u ? filmRhs(pc.n, control.film, i) : -netFlux(pc.n, i) / float(pc.n);
        rhs[i] = b;
        float r = b - laplacianForm(pc.n, i, 0) - loadOperator(i).w * loadPressure(i);
        squares = vec2(b * b, r * r);
    }
    reduceToPartials(squares);
}
