#version 450
#extension GL_GOOGLE_include_directive : require
// The multigrid's right-hand side, and per workgroup the squared size the tolerance is relative
// to and the residual |b - A x|^2 of the first guess (its ghosts filled): mode 0, Stam's
// pressure, b = -(net face flux) / N, relative to |b|; mode 1, the film's surfactant change,
// relative to the size of its terms (filmRhs). A column of cells an invocation (columns.h).
#include "bindings.h"
#include "columns.h"
void main() {
    Column column = interiorColumn(pc.n, 0u);
    int stride = fluidStride(pc.n);
    ProjectionWindows windows = projectionWindows(column, stride);
    float sides[BUBBLE_FLUID_ROWS];
    vec2 squares[BUBBLE_FLUID_ROWS];
    [[unroll]] for (int r = 0; r < kColumnRows; ++r) {
        ProjectionAround a = aroundInWindows(windows, r);
        vec2 b = passMode(pc) == 1u ? filmRhsOf(pc.n, constants.film, a) : vec2(-aroundNetFlux(a) / float(pc.n));
        float residual = multigridResidualOf(b.x, windowForm(windows.pressure, r), a.op[0], a.pressure[4]);
        sides[r] = b.x;
        squares[r] = vec2(b.y * b.y, residual * residual);
    }
    vec2 sum = vec2(0.0);
    [[unroll]] for (int r = 0; r < kColumnRows; ++r)
        if (r < column.rows) {
            rhs[columnCell(column, r, stride)] = sides[r];
            sum += squares[r];
        }
    reduceToPartials(sum);
}
