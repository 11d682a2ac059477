#version 450
#extension GL_GOOGLE_include_directive : require
// The V-cycle's coarse end in one workgroup: the schedule's stages [mg.stage_first,
// mg.stage_first + mg.stage_count) (fluid/multigrid_schedule.h: from mg.level down to the
// coarsest, its Chebyshev-accelerated solve, and back up), one after the other, as the level
// dispatches would run them. On CPU drivers this saves a dispatch's fixed cost for every pass
// over these few cells.
#define BUBBLE_MULTIGRID
#define BUBBLE_MULTIGRID_IN_ONE_WORKGROUP
#include "bindings.h"

// Its workgroup: 8 x the device profile's rows (bindings.h's constant 2, fluid_pipelines.cpp).
const uint kCoarseCycleInvocations = gl_WorkGroupSize.x * gl_WorkGroupSize.y;

MultigridPush stagePush(MultigridStage stage) {
    MultigridPush m = mg;
    LevelLayout l = control.level_layout[stage.level];
    m.n = l.n;
    m.base = l.base;
    m.ghost_first = l.ghost_first;
    m.level = stage.level;
    uint other = stage.kind == kMultigridRestrict ? stage.level - 1u : stage.kind == kMultigridProlong ? stage.level + 1u : stage.level;
    m.other_n = control.level_layout[other].n;
    m.other_base = control.level_layout[other].base;
    return m;
}

// One stage of `kind` by the whole workgroup (called with `kind` and `flip` constant, as
// multigridSourceValue wants). A Chebyshev sweep (weight > 0) blends the Jacobi value with the
// iterate two sweeps back, which the buffer it writes still holds (at the item's own cell; a
// ghost's is the mean of its sources', so the blend commutes with the mean).
void runStage(uint kind, MultigridStage stage, bool flip) {
    MultigridPush m = stagePush(stage);
    bool older_is_zero = (stage.flags & kStageOlderIsZero) != 0u;
    mg_flip = flip;
    // The interior cells first; then each ghost entry from what its sources got (blend
    // included, bindings.h): on these small levels ghost entries outnumber the cells.
    uint per_patch = m.n * m.n;
    for (uint k = gl_LocalInvocationIndex; k < per_patch * m.patches; k += kCoarseCycleInvocations) {
        ivec2 patch_item = quotientRemainder(int(k), int(per_patch));
        ivec2 row_column = quotientRemainder(patch_item.y, int(m.n));
        MultigridItem item = multigridItem(m, uint(row_column.y), uint(row_column.x), uint(patch_item.x));
        float value = multigridItemValue(kind, m, item);
        if (stage.weight > 0.0f) {
            float older = older_is_zero ? 0.0f : (flip ? pressure[item.target] : pressure_out[item.target]);
            value = chebyshevStep(stage.weight, value, older);
        }
        if (flip) pressure[item.target] = value;
        else pressure_out[item.target] = value;
    }
    memoryBarrierBuffer();
    barrier();
    for (uint k = gl_LocalInvocationIndex; k < m.patches * (4u * m.n + 4u); k += kCoarseCycleInvocations) {
        GhostEntry e = loadGhostEntry(m.ghost_first + k);
        float value = ghostMeanOfWritten(e, flip);
        if (flip) pressure[e.ghost] = value;
        else pressure_out[e.ghost] = value;
    }
    memoryBarrierBuffer();
    barrier();
}

void main() {
    for (uint s = mg.stage_first; s < mg.stage_first + mg.stage_count; ++s) {
        MultigridStage stage = schedule[s];
        // The flip as a constant too: loadIterate then loads from one buffer, not both (CPU
        // drivers load storage buffers lane by lane).
        bool flip = (stage.flags & kStageFlipped) != 0u;
        if (stage.kind == kMultigridSmooth) {
            if (flip) runStage(kMultigridSmooth, stage, true);
            else runStage(kMultigridSmooth, stage, false);
        } else if (stage.kind == kMultigridRestrict) {
            if (flip) runStage(kMultigridRestrict, stage, true);
            else runStage(kMultigridRestrict, stage, false);
        } else {
            if (flip) runStage(kMultigridProlong, stage, true);
            else runStage(kMultigridProlong, stage, false);
        }
    }
}
