#version 450
#extension GL_GOOGLE_include_directive : require
// The film's multigrid operator on one level (filmOperator), over cells x, y in [0, n] of each
// patch: what the level's interior stencils read. On the grid (level 0) its coefficients come
// from the state, whose ghosts are filled, and its interior cells' coefficients are stored for
// the coarser levels; these read what film_restrict.comp made of them. A column of cells an
// invocation (columns.h): each cell's Marangoni coefficient is found once, not for each of the
// four operators that read it.
#define BUBBLE_MULTIGRID
#include "bindings.h"
#include "columns.h"
void main() {
    int x = int(gl_GlobalInvocationID.x), y = kColumnRows * int(gl_GlobalInvocationID.y), p = int(gl_GlobalInvocationID.z);
    int size = int(mg.n) + 1;
    if (x >= size || y >= size || p >= int(mg.patches)) return;
    int rows = min(kColumnRows, size - y), stride = fluidStride(mg.n);
    int first = int(mg.base) + fluidIndex(mg.n, p, x, y);
    bool grid_level = mg.level == 0u;
    // Window row w: cell row y - 1 + w (clamped to the column's last), this column and the left one.
    float k[BUBBLE_FLUID_ROWS + 1], k_left[BUBBLE_FLUID_ROWS + 1];
    [[unroll]] for (int w = 0; w < kColumnRows + 1; ++w) {
        int j = first + (min(w, rows) - 1) * stride;
        k[w] = filmCellMarangoni(constants.film, grid_level, j);
        k_left[w] = filmCellMarangoni(constants.film, grid_level, j - 1);
    }
    vec4 operators[BUBBLE_FLUID_ROWS];
    float diagonals[BUBBLE_FLUID_ROWS];
    [[unroll]] for (int r = 0; r < kColumnRows; ++r) {
        int row = min(r, rows - 1), i = first + row * stride;
        diagonals[r] = filmDiagonal(mg, constants.film, i, x, y + row);
        operators[r] = filmOperatorOf(loadStencil(i), k[r + 1], k_left[r + 1], k[r], k_left[r], diagonals[r]);
    }
    [[unroll]] for (int r = 0; r < kColumnRows; ++r)
        if (r < rows) {
            int i = first + r * stride;
            operator_out[i] = operators[r];
            // filmCellCoefficients: the coefficient and the compression term found above.
            if (grid_level && x < int(mg.n) && y + r < int(mg.n)) cell_coefficients_out[i] = vec4(k[r + 1], diagonals[r], 0.0, 0.0);
        }
}
