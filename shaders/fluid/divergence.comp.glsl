#version 450
#extension GL_GOOGLE_include_directive : require
// The multigrid's right-hand side, and per workgroup the squared size the tolerance is relative
// to and the residual |b - A x|^2 of the first guess (its ghosts filled): mode 0, Stam's
// pressure, b = -(net face flux) / N, relative to |b|; mode 1, the film's surfactant change,
// relative to the size of its terms (filmRhs).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    vec2 squares = vec2(0.0);
    if (i >= 0) {
        vec2 b = passMode(pc) == 1u ? filmRhs(pc.n, constants.film, i) : vec2(-netFlux(pc.n, i) / float(pc.n));
        rhs[i] = b.x;
        float r = b.x - laplacianForm(pc.n, i, 0) - loadOperator(i).w * loadPressure(i);
        squares = vec2(b.y * b.y, r * r);
    }
    reduceToPartials(squares);
}
