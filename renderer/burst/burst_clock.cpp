#include "burst/burst_clock.h"

#include "burst/cpu_burst.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubble {

BurstClock::BurstClock(const FluidGrid& grid, const FluidParams& fluid, const BurstParams& burst) : grid_(grid), burst_(burst) {
    base_.n = grid.n;
    base_.patches = grid.patches;
    base_.rupture_nm = float(fluid.rupture_nm);
    base_.tension = float(kWaterSurfaceTension);
    base_.rt = float(kGasConstant * fluid.temperature);
    base_.metres_per_unit = float(fluid.metres_per_unit);
    // Droplets fall as drops do, whatever the film's model makes of gravity (unless it is off).
    const double g = fluid.gravity >= 0 ? fluid.gravity : 9.81;
    base_.gravity = glm::vec4(glm::vec3(grid.gravity_direction * (g / fluid.metres_per_unit)), burst.droplets ? 0.01f : 0.0f);
}

gpu::BurstPush BurstClock::push(double clock) const {
    gpu::BurstPush p = base_;
    p.time = float(clock);
    return p;
}

std::optional<gpu::BurstPush> BurstClock::rupturePush() const {
    if (base_.rupture_nm <= 0) return std::nullopt;
    gpu::BurstPush p = push(0.0);
    p.mode = gpu::kSeedRupture;
    return p;
}

gpu::BurstPush BurstClock::pokePush(glm::dvec3 world) const {
    int nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    forEachInterior(grid_, [&](int, int, int, int i) {
        const double d = glm::length(glm::dvec3(glm::vec3(grid_.cell_pos[size_t(i)])) - world);
        if (d < best) best = d, nearest = i;
    });
    const glm::vec4 at = grid_.cell_pos[size_t(nearest)];
    gpu::BurstPush p = push(clock_);
    p.mode = gpu::kSeedPoint;
    p.origin = glm::vec4(glm::vec3(at), float(clock_));
    // Two and a half cells: the cells around the poke start from their straight distance, which
    // rounds the front from its first sub-step on.
    p.seed_radius = 2.5f * std::sqrt(at.w) / float(grid_.n);
    return p;
}

bool BurstClock::scheduledPokeDue(double now) {
    if (!burst_.at || scheduled_done_ || now + 1e-9 < burst_.time) return false;
    scheduled_done_ = true;
    return true;
}

void BurstClock::start(const std::vector<glm::vec4>& film, double now) {
    started_ = true;
    start_time_ = now;
    clock_ = 0;
    // Half the time a rim takes to cross a cell of the film's fastest percent: a few thinner
    // cells (where it ruptured) would slow every sub-step down to theirs. Where the front runs
    // faster than a cell per relax pass, its arrival times still converge, a sub-step later.
    std::vector<double> crossing;
    crossing.reserve(grid_.interiorCount());
    forEachInterior(grid_, [&](int, int, int, int i) {
        const double side = std::min(glm::length(glm::vec3(grid_.cell_pu[size_t(i)])), glm::length(glm::vec3(grid_.cell_pv[size_t(i)]))) / grid_.n;
        crossing.push_back(side / burstRimSpeed(base_, film[size_t(i)]));
    });
    const auto percentile = crossing.begin() + long(crossing.size() / 100);
    std::nth_element(crossing.begin(), percentile, crossing.end());
    sub_step_ = 0.5 * *percentile;
    const double slowest = *std::max_element(crossing.begin(), crossing.end());
    crossing_sub_steps_ = slowest / sub_step_ < double(kMaxSubSteps) ? std::max(1L, long(std::ceil(slowest / sub_step_))) : kMaxSubSteps;
}

void BurstClock::reset() {
    started_ = scheduled_done_ = false;
    start_time_ = clock_ = 0;
}

void BurstClock::advance(double seconds, const std::function<bool(const gpu::BurstPush&)>& sub_step) {
    if (!started_ || seconds <= 0) return;
    const double start = clock_, end = clock_ + seconds, steps_needed = std::ceil(seconds / sub_step_ - 1e-9);
    const long steps = steps_needed < double(kMaxSubSteps) ? std::max(1L, long(steps_needed)) : kMaxSubSteps;
    clock_ = end;
    for (long k = 1; k <= steps; ++k)
        if (!sub_step(push(k == steps ? end : start + seconds * double(k) / double(steps)))) break;
}

std::vector<gpu::BurstPush> BurstClock::advance(double seconds) {
    std::vector<gpu::BurstPush> pushes;
    advance(seconds, [&](const gpu::BurstPush& p) {
        pushes.push_back(p);
        return true;
    });
    return pushes;
}

BurstFigures burstFigures(const FluidGrid& grid, const FluidParams& fluid, const BurstClock& clock,
                          const std::vector<glm::vec4>& record, const std::vector<glm::vec4>& film, PatchRange patches) {
    BurstFigures f;
    const double s = fluid.metres_per_unit, to_m3 = 1e-9 * s * s / (double(grid.n) * grid.n);
    double swept_area = 0, latest = 0, film_area = 0;
    uint32_t cells = 0;
    forEachInterior(grid, [&](int p, int, int, int i) {
        if (!patches.has(p)) return;
        const double area = grid.cell_pos[size_t(i)].w; // x N^2, units^2
        film_area += area;
        ++cells;
        const glm::vec4 b = record[size_t(i)];
        f.rim_volume_m3 += b.y * area * to_m3;
        if (b.w != 0.0f) {
            ++f.swept_cells;
            swept_area += area;
            latest = std::max(latest, double(b.x));
        } else {
            f.film_volume_m3 += std::max(film[size_t(i)].z, 0.0f) * area * to_m3;
        }
    });
    // The cells' areas sum to the film's only to rounding: a fraction, so at most 1.
    const double whole = patches.whole() ? grid.area * double(grid.n) * grid.n : film_area;
    f.area_fraction = whole > 0 ? std::clamp(swept_area / whole, 0.0, 1.0) : 0.0;
    if (clock.started() && f.swept_cells == cells) f.gone_time_s = clock.startTime() + latest;
    return f;
}

} // namespace bubble
