#version 450
#extension GL_GOOGLE_include_directive : require
// One Chebyshev-accelerated Jacobi sweep of implicit diffusion for all four components: x_k in
// state_in, b in state_b, x_k-1 in state_c, the sweep's weight in `coefficient`.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i >= 0) state_out[i] = diffuseChebyshev(pc.n, pc.kappa_dt, pc.coefficient, i);
}
