#version 450
#extension GL_GOOGLE_include_directive : require
// |b - A p|^2 per workgroup.
#include "bindings.h"
void main() {
    float sum = 0.0;
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        if (i < 0) continue;
        float residual = RHS(i) - applyLaplacianForm(pc.n, i);
        sum += residual * residual;
    }
    reduceToPartials(vec2(sum, 0.0));
}
