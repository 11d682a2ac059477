#version 450
#extension GL_GOOGLE_include_directive : require
// Down one level: the finer level's residual (in pressure) becomes this level's right-hand
// side, and the first Jacobi sweep from a zero guess goes to pressure_out.
#define BUBBLE_MULTIGRID
#include "bindings.h"
void main() {
    MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
    if (item.count == 0u) return;
    float sum = 0.0;
    for (uint s = 0u; s < item.count; ++s) {
        int c = multigridSource(item, s);
        float r = restrictedResidual(mg, c);
        if (item.first == kMultigridSelf) rhs[c] = r;
        sum += mg.omega * r * COEF(c).w;
    }
    pressure_out[item.target] = sum / float(item.count);
}
