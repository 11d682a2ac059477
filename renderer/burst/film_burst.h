#pragma once
// A run's burst, for simulate, render and the viewer: what starts it (the film thinning below
// the rupture thickness, the scheduled poke, the user's pokes), its clock and its passes on an
// engine. While it runs the flow stands still: the burst takes milliseconds (in a scene of
// several films the others flow on once its front has stopped: Simulation::flowResumed).
#include "burst/burst_clock.h"
#include "burst/burst_engine.h"

#include <functional>

namespace bubble {

class FilmBurst {
public:
    // `film` gives the flow's state cells (plane 0 first) as the engine reads them: called once,
    // when the burst starts (its sub-step follows from the film).
    using FilmCells = std::function<std::vector<glm::vec4>()>;
    FilmBurst(const FluidGrid& grid, const FluidParams& fluid, const BurstParams& burst, BurstEngine& engine);

    // After a flow step that ended at simulated time `now`: the scheduled poke when it is due,
    // else the rupture check. True once the burst is on (from then on, step no more flow).
    bool afterFlowStep(double now, const FilmCells& film);
    // The scheduled poke's point once it is due at `now` (once).
    std::optional<glm::dvec3> duePoke(double now) {
        return clock_.scheduledPokeDue(now) ? clock_.params().at : std::nullopt;
    }
    // A poke at the surface point nearest `world` (the burst starts if it has not).
    void poke(glm::dvec3 world, double now, const FilmCells& film);
    // The viewer records the seed pass into its frames instead (rupturePush) and calls this at
    // the next frames: true once the GPU has found a rupture, when the burst starts at `now`.
    bool ruptureFound(double now, uint32_t seeded_cells, const FilmCells& film);
    std::optional<gpu::BurstPush> rupturePush() const { return started() ? std::nullopt : clock_.rupturePush(); }
    // The burst's clock `seconds` further, in sub-steps while its front moves: none once the
    // film is gone, nor once the front has swept no cell for longer than the slowest cell takes.
    void advance(double seconds);
    // The same, for a caller that records the sub-steps itself: their pushes.
    std::vector<gpu::BurstPush> plan(double seconds);
    bool started() const { return clock_.started(); }
    bool gone() { return clock_.started() && engine_.swept() == grid_.interiorCount(); }
    // The front has swept no cell for longer than the slowest cell takes: what it has not
    // reached (another film of the scene) it never will.
    bool frontStopped() const { return clock_.started() && idle_sub_steps_ > idleLimit(); }
    // Simulated time: the burst's start plus its clock, or `flow_time` before it starts.
    double time(double flow_time) const { return started() ? clock_.startTime() + clock_.clock() : flow_time; }
    const BurstClock& clock() const { return clock_; }
    void reset();

private:
    long idleLimit() const { return 2 * clock_.crossingSubSteps() + BUBBLE_BURST_RELAX_PASSES; }
    const FluidGrid& grid_;
    BurstClock clock_;
    BurstEngine& engine_;
    long idle_sub_steps_ = 0; // since the front last swept a cell
};

} // namespace bubble
