#include "burst/film_burst.h"

namespace bubble {

FilmBurst::FilmBurst(const FluidGrid& grid, const FluidParams& fluid, const BurstParams& burst, BurstEngine& engine)
    : grid_(grid), clock_(grid, fluid, burst), engine_(engine) {}

bool FilmBurst::afterFlowStep(double now, const FilmCells& film) {
    if (started()) return true;
    if (const auto due = duePoke(now)) {
        poke(*due, now, film);
    } else if (const auto rupture = clock_.rupturePush(); rupture && engine_.seed(*rupture) > 0) {
        clock_.start(film(), now);
    }
    return started();
}

void FilmBurst::poke(glm::dvec3 world, double now, const FilmCells& film) {
    if (!started()) clock_.start(film(), now);
    engine_.seed(clock_.pokePush(world));
    idle_sub_steps_ = 0;
}

bool FilmBurst::ruptureFound(double now, uint32_t seeded_cells, const FilmCells& film) {
    if (!started() && seeded_cells > 0) clock_.start(film(), now);
    return started();
}

std::vector<gpu::BurstPush> FilmBurst::plan(double seconds) {
    if (!started()) return {};
    std::vector<gpu::BurstPush> pushes = clock_.advance(seconds); // the clock goes on once the film is gone
    if (gone()) pushes.clear();
    return pushes;
}

void FilmBurst::advance(double seconds) {
    // Each sub-step costs the same whatever the bubble's size, and a small bubble bursts in a
    // small fraction of a step: stop when the front does.
    uint32_t swept = engine_.swept();
    clock_.advance(seconds, [&](const gpu::BurstPush& p) {
        if (swept == grid_.interiorCount() || idle_sub_steps_ > idleLimit()) return false;
        engine_.subStep(p);
        const uint32_t now = engine_.swept();
        idle_sub_steps_ = now == swept ? idle_sub_steps_ + 1 : 0;
        swept = now;
        return true;
    });
}

void FilmBurst::reset() {
    clock_.reset();
    engine_.reset();
    idle_sub_steps_ = 0;
}

} // namespace bubble
