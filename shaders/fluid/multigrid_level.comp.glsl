#version 450
#extension GL_GOOGLE_include_directive : require
// One multigrid pass over a level, pressure -> pressure_out: a pipeline per kind of pass
// (smooth, restrict or prolong) and per part of the level it covers (fluid.h): all of it
// (interior cells, then ghost entries, over multigridRows(n) rows), or its interior cells alone
// in columns (straight-line code: CPU drivers run both sides of a branch), or its ghost entries alone,
// dispatched after the interior cells and reading what those got.
// A Chebyshev sweep of the coarsest level (mg.weight > 0, where that level is too large for
// the coarse cycle's one workgroup) blends with the iterate two sweeps back, which the buffer
// it writes still holds at the item's own target.
#define BUBBLE_MULTIGRID
#include "bindings.h"
#include "columns.h"

void writeItem(int target, float value) {
    if (mg.weight > 0.0) {
        float older = (mg.stage_flags & kStageOlderIsZero) != 0u ? 0.0 : pressure_out[target];
        value = chebyshevStep(mg.weight, value, older);
    }
    pressure_out[target] = value;
}
layout(constant_id = 0) const uint kPassKind = kMultigridSmooth;
layout(constant_id = 1) const uint kPassPart = kLevelWhole;
void main() {
    if (kPassPart == kLevelInterior) { // a column of cells (columns.h), computed before it is stored
        Column column = interiorColumn(mg.n, mg.base);
        if (column.rows == 0) return;
        int stride = fluidStride(mg.n);
        float values[BUBBLE_FLUID_ROWS];
        if (kPassKind == kMultigridSmooth) {
            ScalarWindow window = iterateWindow(column, stride);
            [[unroll]] for (int r = 0; r < kColumnRows; ++r) {
                float residual;
                values[r] = windowSmooth(window, r, columnCell(column, r, stride), mg.omega, residual);
            }
        } else if (kPassKind == kMultigridRestrict && mg.other_n == 2u * mg.n) {
            float sums[BUBBLE_FLUID_ROWS];
            halvedResiduals(mg, column, sums);
            [[unroll]] for (int r = 0; r < kColumnRows; ++r) {
                int i = columnCell(column, r, stride);
                if (r < column.rows) storeRhs(i, sums[r]);
                values[r] = mg.omega * sums[r] * multigridInverseDiagonal(mg.n, mg.omega, i); // multigridSourceValue's
            }
        } else {
            [[unroll]] for (int r = 0; r < kColumnRows; ++r) {
                int i = columnCell(column, r, stride);
                values[r] = multigridSourceValue(kPassKind, mg, MultigridItem(i, kMultigridSelf, 1u), i);
            }
        }
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            if (r < column.rows) writeItem(columnCell(column, r, stride), values[r]);
    } else if (kPassPart == kLevelGhosts) {
        // After the interior pass: each ghost from what its sources got there (blend included).
        uint k = flatInvocation();
        if (k >= mg.patches * (4u * mg.n + 4u)) return;
        GhostEntry e = loadGhostEntry(mg.ghost_first + k);
        pressure_out[e.ghost] = ghostMeanOfWritten(e, false);
    } else {
        MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
        if (item.count > 0u) writeItem(item.target, multigridItemValue(kPassKind, mg, item));
    }
}
