#version 450
#extension GL_GOOGLE_include_directive : require
// The V-cycle's last pass, a smoothing of the finest level (pressure -> pressure_out) over its
// interior cells or all of it (kPassPart, as multigrid_level.comp), that also sums the squared
// residual it smooths per workgroup: the cycle's convergence check, without a pass of its own.
// (A shader of its own: what a pipeline's shader can reach, even behind a constant, counts as
// used, and the other level passes would write the partials.)
#define BUBBLE_MULTIGRID
#include "bindings.h"

layout(constant_id = 1) const uint kPassPart = kLevelInterior;
void main() {
    float residual = 0.0;
    if (kPassPart == kLevelInterior) {
        if (gl_GlobalInvocationID.x < mg.n && gl_GlobalInvocationID.y < mg.n) {
            int i = int(mg.base) + fluidIndex(mg.n, int(gl_GlobalInvocationID.z), int(gl_GlobalInvocationID.x), int(gl_GlobalInvocationID.y));
            residual = multigridResidual(mg.n, i);
            pressure_out[i] = multigridSmoothFrom(mg.n, mg.omega, i, residual);
        }
    } else {
        MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
        if (item.count > 0u) pressure_out[item.target] = multigridItemValue(kMultigridSmooth, mg, item);
        if (item.first == kMultigridSelf && item.count > 0u) residual = multigridResidual(mg.n, item.target);
    }
    reduceToPartials(vec2(residual * residual, 0.0));
}
