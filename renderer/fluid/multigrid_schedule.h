#pragma once
// The pressure's V-cycle as one table of stages, built once from the grid's levels: the CPU
// reference runs it stage by stage, the GPU solver records a dispatch per stage above the
// coarse part and hands the coarse part to the coarse-cycle kernel, which reads the same table
// from a buffer. None of them writes the cycle out by itself, so they cannot drift apart.
#include "fluid/fluid_grid.h"
#include "fluid/step_plan.h"

#include <vector>

namespace bubble {

struct MultigridSchedule {
    std::vector<gpu::MultigridStage> stages; // one V-cycle, in order
    // Stages on levels >= coarse_level, [coarse_first, coarse_first + coarse_count): one
    // contiguous run (down from coarse_level's restriction, the coarsest solve, back up to
    // coarse_level's last smoothing); none where coarse_level is the level count.
    int coarse_level = 0;
    uint32_t coarse_first = 0;
    uint32_t coarse_count = 0;
};

// Level 0: two damped Jacobi sweeps; each coarser level (the patches' levels, then the aggregate
// level where the grid has one, FluidGrid::aggregate_levels): the restriction (its first sweep
// from zero) and one sweep, the coarsest grid.coarse_sweeps Chebyshev-accelerated sweeps (odd:
// the result lands in the buffer the cycle reads on the way up); on the way up each level
// takes the coarser one's correction and one sweep (kMultigridProlongAggregate from the aggregate
// level). `coarse_level` (1 to the level count, FluidGrid::multigridLevelCount)
// marks where the coarse part starts.
MultigridSchedule buildMultigridSchedule(const FluidGrid& grid, int coarse_level);

// The most Chebyshev sweeps the coarsest level's solve takes (planCoarseSolve).
inline constexpr int kMostCoarseSweeps = 511;

} // namespace bubble
