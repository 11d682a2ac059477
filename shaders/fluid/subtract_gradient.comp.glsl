#version 450
#extension GL_GOOGLE_include_directive : require
// The end of the projection (mode 0, Stam's): face fluxes minus the pressure flux, averaged
// back to the cells, and the drainage of thickness (coefficient = kappa; 0: none). Mode 1, the
// film's: its update from the surfactant's change (filmUpdate), a column of cells an invocation
// (columns.h). The other planes carried over unchanged. Sums the film volume and surfactant
// after it per workgroup.
#include "bindings.h"
#include "columns.h"
void main() {
    Column column = interiorColumn(pc.n, 0u);
    int stride = fluidStride(pc.n);
    vec4 updated[BUBBLE_FLUID_ROWS];
    if (passMode(pc) == 1u) {
        ProjectionWindows windows = projectionWindows(column, stride);
        [[unroll]] for (int r = 0; r < kColumnRows; ++r) updated[r] = filmUpdateOf(pc.n, constants.film, aroundInWindows(windows, r));
    } else {
        // kappa goes as 1 / h_mean^2 (passCoefficients): from the push's mean to the current one.
        float h_ratio = pc.h_reference > 0.0 ? pc.h_reference / currentMeanThickness() : 1.0;
        int x = int(min(gl_GlobalInvocationID.x, pc.n - 1u)), y = kColumnRows * int(gl_GlobalInvocationID.y);
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            updated[r] = projectAndDrain(pc.n, pc.dt, pc.coefficient * h_ratio * h_ratio, int(gl_GlobalInvocationID.z), x,
                                         min(y + r, int(pc.n) - 1));
    }
    vec2 totals = vec2(0.0);
    [[unroll]] for (int r = 0; r < kColumnRows; ++r)
        if (r < column.rows) {
            int i = columnCell(column, r, stride);
            state_out[i] = updated[r];
            totals += cellTotals(updated[r], i);
            for (uint k = 1u; k < BUBBLE_STATE_PLANES; ++k) {
                int offset = statePlaneOffset(pc.n, pc.patches, k);
                state_out[i + offset] = loadState(i + offset);
            }
        }
    reduceFilmTotals(totals);
}
