#version 450
#extension GL_GOOGLE_include_directive : require
// The film's multigrid operator on one level (filmOperator), over cells x, y in [0, n] of each
// patch: what the level's interior stencils read. On the grid (level 0) its coefficients come
// from the state, whose ghosts are filled, and its interior cells' coefficients are stored for
// the coarser levels; these read what film_restrict.comp made of them.
#define BUBBLE_MULTIGRID
#include "bindings.h"
void main() {
    int x = int(gl_GlobalInvocationID.x), y = int(gl_GlobalInvocationID.y), p = int(gl_GlobalInvocationID.z);
    if (x > int(mg.n) || y > int(mg.n) || p >= int(mg.patches)) return;
    int i = int(mg.base) + fluidIndex(mg.n, p, x, y);
    operator_out[i] = filmOperator(mg, control.film, p, x, y);
    if (mg.level == 0u && x < int(mg.n) && y < int(mg.n)) cell_coefficients_out[i] = filmCellCoefficients(mg.n, control.film, i);
}
