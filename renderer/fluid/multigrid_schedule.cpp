#include "fluid/multigrid_schedule.h"

#include <stdexcept>

namespace bubble {

using namespace bubble::gpu;

MultigridSchedule buildMultigridSchedule(const FluidGrid& grid, int coarse_level) {
    const int levels = grid.multigridLevelCount(), patch_levels = int(grid.levels.size());
    if (levels < 2) throw std::logic_error("the pressure's multigrid needs two grid levels at least");
    if (coarse_level < 1 || coarse_level > levels) throw std::logic_error("multigrid schedule: bad coarse level");
    if (grid.coarse_sweeps % 2 == 0) throw std::logic_error("multigrid schedule: the coarsest solve needs an odd sweep count");
    MultigridSchedule schedule;
    schedule.coarse_level = coarse_level;
    auto& stages = schedule.stages;
    // Not flipped: reads pressure (a), writes pressure_b (b); flipped: the other way round.
    auto add = [&](uint32_t kind, int level, bool flipped, float weight = 0.0f, bool older_is_zero = false) {
        if (level == coarse_level && kind == kMultigridRestrict) schedule.coarse_first = uint32_t(stages.size());
        stages.push_back({kind, uint32_t(level), (flipped ? kStageFlipped : 0u) | (older_is_zero ? kStageOlderIsZero : 0u), weight});
    };
    add(kMultigridSmooth, 0, false);
    add(kMultigridSmooth, 0, true);
    for (int level = 1; level < levels; ++level) {
        add(kMultigridRestrict, level, false);
        if (level < levels - 1) add(kMultigridSmooth, level, true);
    }
    // The restriction made iterate 1 in b; sweeps alternate b -> a, a -> b, ..., ending in a.
    double weight = 1.0;
    for (uint32_t sweep = 0; sweep < grid.coarse_sweeps; ++sweep) {
        weight = chebyshevWeight(grid.coarse_rho, sweep + 2, weight);
        add(kMultigridSmooth, levels - 1, sweep % 2 == 0, float(weight), sweep == 0);
    }
    // After the correction the two finest levels smooth three times, the others once: on the
    // 54-patch bubble a V-cycle then leaves a ninth of the residual instead of a fifth, and a
    // step needs 2.1 cycles instead of 2.9 (the cube at 64: 1.3 instead of 1.6): fewer cycles for
    // a few more sweeps.
    for (int level = levels - 2; level >= 0; --level) {
        add(level == patch_levels - 1 && levels > patch_levels ? kMultigridProlongAggregate : kMultigridProlong, level, false);
        add(kMultigridSmooth, level, true);
        if (level <= 1) {
            add(kMultigridSmooth, level, false);
            add(kMultigridSmooth, level, true);
        }
    }
    if (coarse_level == levels) schedule.coarse_first = uint32_t(stages.size()); // no coarse part
    uint32_t end = schedule.coarse_first;
    while (end < stages.size() && int(stages[end].level) >= coarse_level) ++end;
    schedule.coarse_count = end - schedule.coarse_first;
    return schedule;
}

} // namespace bubble
