#version 450
#extension GL_GOOGLE_include_directive : require
// One Chebyshev-accelerated Jacobi sweep of implicit diffusion for every plane (each with its
// own diffusivities; 0 carries a component through unchanged): x_k in state_in, b in state_b,
// x_k-1 in state_c, the sweep's weight in `coefficient`.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i < 0) return;
    for (uint k = 0u; k < BUBBLE_STATE_PLANES; ++k) {
        int offset = statePlaneOffset(pc.n, pc.patches, k);
        state_out[i + offset] = diffuseChebyshev(pc.n, control.planes[k].kappa_dt, pc.coefficient, i, offset);
    }
}
