#version 450
#extension GL_GOOGLE_include_directive : require
// One Jacobi sweep of implicit diffusion for all four components.
#define FIELD(i) state_in[i]
#define FIELD_B(i) state_b[i]
#define FIELD_T vec4
#define BUBBLE_FIELD_VEC4
#include "bindings.h"
void main() {
    int i = interiorIndex();
    if (i >= 0) state_out[i] = diffuseJacobi(pc.n, pc.kappa_dt, i);
}
