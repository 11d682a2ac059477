#version 450
#extension GL_GOOGLE_include_directive : require
// The film's cell coefficients of a coarser level from the finer one's, over the level's
// interior cells and ghost entries (filmCoefficientsItem).
#define BUBBLE_MULTIGRID
#include "bindings.h"
void main() {
    MultigridItem item = multigridItem(mg, gl_GlobalInvocationID.x, gl_GlobalInvocationID.y, gl_GlobalInvocationID.z);
    if (item.count > 0u) cell_coefficients_out[item.target] = filmCoefficientsItem(mg, item);
}
