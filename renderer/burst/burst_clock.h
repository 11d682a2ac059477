#pragma once
// The burst's clock and the pushes of its passes: when it starts (the film ruptured, or a poke),
// the sub-steps it takes (the front moves half a cell at most in one), and what frames show of
// it (BurstParams::slowdown). The passes themselves run on a BurstEngine.
#include "burst/burst_params.h"
#include "fluid/fluid_grid.h"
#include "fluid/fluid_params.h"
#include "fluid/fluid_state.h"

#include "common/burst.h"

#include <functional>
#include <optional>
#include <vector>

namespace bubble {

class BurstClock {
public:
    BurstClock(const FluidGrid& grid, const FluidParams& fluid, const BurstParams& burst);

    const BurstParams& params() const { return burst_; }
    bool started() const { return started_; }
    double startTime() const { return start_time_; } // simulated seconds when it began
    double clock() const { return clock_; }           // seconds since
    double subStep() const { return sub_step_; }      // its sub-step, s

    // The seed pass that finds where the film is thinner than the rupture thickness (none when
    // that is 0), at the burst's time 0: run it after each flow step until the burst starts.
    std::optional<gpu::BurstPush> rupturePush() const;
    // The seed pass of a poke at the surface point nearest `world`, at the current clock.
    gpu::BurstPush pokePush(glm::dvec3 world) const;
    // Whether the scheduled poke (BurstParams::at, time) is due at simulated time `now`; true
    // once.
    bool scheduledPokeDue(double now);

    // The burst begins at simulated time `now` in the film `film` (the flow's state cells, which
    // stay as they are from here on): its sub-step follows from the film's fastest rim.
    void start(const std::vector<glm::vec4>& film, double now);
    void reset();
    // The pushes of the sub-steps that take the clock `seconds` further: at most
    // kMaxSubSteps, longer ones past that (the front then lags, and catches up as the arrival
    // times converge).
    std::vector<gpu::BurstPush> advance(double seconds);
    // The same one push at a time, while `sub_step` returns true; the clock goes all the way.
    void advance(double seconds, const std::function<bool(const gpu::BurstPush&)>& sub_step);
    // Sub-steps the slowest cell's rim takes to cross it, at least one: a front that sweeps
    // no new cell in more has stopped (what is left is out of its reach).
    long crossingSubSteps() const { return crossing_sub_steps_; }
    static constexpr long kMaxSubSteps = 1 << 14;
    gpu::BurstPush push(double clock) const; // the passes' push at burst time `clock`

private:
    const FluidGrid& grid_;
    BurstParams burst_;
    gpu::BurstPush base_{};
    bool started_ = false, scheduled_done_ = false;
    double start_time_ = 0, clock_ = 0, sub_step_ = 0;
    long crossing_sub_steps_ = 1;
};

// What a burst record says, in SI units.
struct BurstFigures {
    double area_fraction = 0;  // of the surface, swept by the front
    double film_volume_m3 = 0; // liquid still in the film
    double rim_volume_m3 = 0;  // liquid the rim (and its droplets) holds
    uint32_t swept_cells = 0;
    std::optional<double> gone_time_s; // simulated time the last film went, once it has
};
// Of the film on `patches` (one film of the scene's, fluid_state.h), or the whole grid.
BurstFigures burstFigures(const FluidGrid& grid, const FluidParams& fluid, const BurstClock& clock,
                          const std::vector<glm::vec4>& record, const std::vector<glm::vec4>& film, PatchRange patches = {});

} // namespace bubble
