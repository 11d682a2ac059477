#version 450
#extension GL_GOOGLE_include_directive : require
// The V-cycle's coarse end in one workgroup: from level mg.level (restricted from the level
// above) down to the coarsest, solved by mg.sweeps (odd) Chebyshev-accelerated Jacobi sweeps
// (multigrid_kernels.h), and back up to
// mg.level, pass for pass as the level dispatches would run them (cpu_solver.cpp's vCycle).
// On CPU drivers this saves a dispatch's fixed cost for every pass over these few cells.
// Then counts the V-cycle.
#define BUBBLE_MULTIGRID
#define BUBBLE_MULTIGRID_IN_ONE_WORKGROUP
#include "bindings.h"

MultigridPush levelPush(uint level, uint other) {
    MultigridPush m = mg;
    LevelLayout l = control.level_layout[level];
    m.n = l.n;
    m.base = l.base;
    m.ghost_first = l.ghost_first;
    m.level = level;
    m.other_n = control.level_layout[other].n;
    m.other_base = control.level_layout[other].base;
    return m;
}

// One level pass by the whole workgroup; flip: read pressure_out and write pressure (else
// the other way round), as the level dispatches' two descriptor sets do. Called with `kind`
// constant, as multigridSourceValue wants. A Chebyshev sweep (weight > 0) blends the Jacobi
// value with the iterate two sweeps back, which the buffer it writes still holds (at the item's
// own cell; a ghost's is the mean of its sources', so the blend commutes with the mean);
// `older_is_zero` for the first, whose older iterate is the zero guess.
void levelPass(uint kind, MultigridPush m, bool flip, float weight, bool older_is_zero) {
    mg_flip = flip;
    uint per_patch = m.n * multigridRows(m.n);
    for (uint k = gl_LocalInvocationIndex; k < per_patch * m.patches; k += BUBBLE_FLUID_WORKGROUP) {
        ivec2 patch_item = quotientRemainder(int(k), int(per_patch));
        ivec2 row_column = quotientRemainder(patch_item.y, int(m.n));
        MultigridItem item = multigridItem(m, uint(row_column.y), uint(row_column.x), uint(patch_item.x));
        if (item.count == 0u) continue;
        float value = multigridItemValue(kind, m, item);
        if (weight > 0.0f) {
            float older = older_is_zero ? 0.0f : (flip ? pressure[item.target] : pressure_out[item.target]);
            value = chebyshevStep(weight, value, older);
        }
        if (flip) pressure[item.target] = value;
        else pressure_out[item.target] = value;
    }
    memoryBarrierBuffer();
    barrier();
}

void levelPass(uint kind, MultigridPush m, bool flip) { levelPass(kind, m, flip, 0.0f, false); }

void main() {
    uint coarsest = control.levels - 1u;
    for (uint level = mg.level; level < coarsest; ++level) {
        levelPass(kMultigridRestrict, levelPush(level, level - 1u), false);
        levelPass(kMultigridSmooth, levelPush(level, level), true);
    }
    levelPass(kMultigridRestrict, levelPush(coarsest, coarsest - 1u), false);
    // mg.sweeps (odd) sweeps, from pressure_out back to pressure; in pairs, so each pass's
    // buffers are known when it compiles. The restriction made iterate 1.
    MultigridPush solve = levelPush(coarsest, coarsest);
    float weight = chebyshevWeight(mg.rho, 2u, 1.0f);
    levelPass(kMultigridSmooth, solve, true, weight, true);
    for (uint sweep = 1u; sweep < mg.sweeps; sweep += 2u) {
        weight = chebyshevWeight(mg.rho, sweep + 2u, weight);
        levelPass(kMultigridSmooth, solve, false, weight, false);
        weight = chebyshevWeight(mg.rho, sweep + 3u, weight);
        levelPass(kMultigridSmooth, solve, true, weight, false);
    }
    for (uint level = coarsest; level-- > mg.level;) {
        levelPass(kMultigridProlong, levelPush(level, level + 1u), false);
        levelPass(kMultigridSmooth, levelPush(level, level), true);
    }
    if (gl_LocalInvocationIndex == 0u) control.iterations += 1u;
}
