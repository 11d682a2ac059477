#version 450
#extension GL_GOOGLE_include_directive : require
// The V-cycle's last pass, a smoothing of the finest level (pressure -> pressure_out) over its
// interior cells or all of it (kPassPart, as multigrid_level.comp), that also sums the squared
// residual it smooths per workgroup: the cycle's convergence check, without a pass of its own.
// (A shader of its own: what a pipeline's shader can reach, even behind a constant, counts as
// used, and the other level passes would write the partials.)
#define BUBBLE_MULTIGRID
#include "bindings.h"
#include "columns.h"

layout(constant_id = 1) const uint kPassPart = kLevelInterior;
void main() {
    float squares = 0.0;
    if (kPassPart == kLevelInterior) {
        Column column = interiorColumn(mg.n, mg.base); // (columns.h) computed, then stored
        int stride = fluidStride(mg.n);
        ScalarWindow window = iterateWindow(column, stride);
        float values[BUBBLE_FLUID_ROWS], residuals[BUBBLE_FLUID_ROWS];
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            values[r] = windowSmooth(window, r, columnCell(column, r, stride), mg.omega, residuals[r]);
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            if (r < column.rows) {
                pressure_out[columnCell(column, r, stride)] = values[r];
                squares += residuals[r] * residuals[r];
            }
    } else {
        MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
        if (item.count > 0u) pressure_out[item.target] = multigridItemValue(kMultigridSmooth, mg, item);
        if (item.first == kMultigridSelf && item.count > 0u) {
            float residual = multigridResidual(mg.n, item.target);
            squares = residual * residual;
        }
    }
    reduceToPartials(vec2(squares, 0.0));
}
