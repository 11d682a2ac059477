#version 450
#extension GL_GOOGLE_include_directive : require
// One Chebyshev-accelerated Jacobi sweep of implicit diffusion for every plane (each with its
// own diffusivities; 0 carries a component through unchanged): x_k in state_in, b in state_b,
// x_k-1 in state_c, the sweep's weight in `coefficient`. A column of cells an invocation
// (columns.h): the rows are computed first and stored after, since loads that follow a store
// are not shared.
#include "bindings.h"
#include "columns.h"
void main() {
    Column column = interiorColumn(pc.n, 0u);
    int stride = fluidStride(pc.n);
    [[unroll]] for (uint k = 0u; k < BUBBLE_STATE_PLANES; ++k) {
        int offset = statePlaneOffset(pc.n, pc.patches, k);
        vec4 kappa_dt = constants.planes[k].kappa_dt;
        VectorWindow window = stateWindow(column, stride, offset);
        vec4 swept[BUBBLE_FLUID_ROWS];
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            swept[r] = diffuseChebyshevFrom(pc.n, kappa_dt, pc.coefficient, columnCell(column, r, stride), offset,
                                            window.middle[r + 1], windowForm(window, r), window.stencil[r]);
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            if (r < column.rows) state_out[columnCell(column, r, stride) + offset] = swept[r];
    }
}
