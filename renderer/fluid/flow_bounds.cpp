#include "fluid/flow_bounds.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bubble {

namespace {

// No flow of the film comes near these: drainage and Marangoni flows run at mm/s to m/s, the
// air flow at most 2 m/s (a burst's rim, faster, is not the flow's), and the most extreme
// settings (a 200 m bubble at 10 g with the least air friction) reach 40 m/s over its mass and
// drain 1 mm of film into its lowest cells. A diverged step goes past both within steps.
constexpr double kSpeedBound = 340;       // m/s, over the whole film's mass: the speed of sound in air
constexpr double kThicknessFactor = 1000; // of the starting maximum
constexpr double kThicknessFloorNm = 1e7; // 1 cm

} // namespace

FlowBounds flowBounds(const FilmFigures& start) {
    const double mass = kLiquidDensity * std::max(start.volume_m3, 0.0);
    return {std::max(kThicknessFactor * start.thickness_max_nm, kThicknessFloorNm), 0.5 * mass * kSpeedBound * kSpeedBound};
}

std::string flowBoundsProblem(const FilmFigures& f, const FlowBounds& b) {
    char text[256];
    if (f.nonfinite > 0) std::snprintf(text, sizeof text, "%ld values of its state are not finite", f.nonfinite);
    else if (!(f.kinetic_energy_j <= b.kinetic_energy_max_j))
        std::snprintf(text, sizeof text, "its kinetic energy %.3g J is above %.3g J (the film's mass at %.0f m/s)", f.kinetic_energy_j,
                      b.kinetic_energy_max_j, kSpeedBound);
    else if (!(f.thickness_max_nm <= b.thickness_max_nm))
        std::snprintf(text, sizeof text, "its thickness %.3g nm is above %.3g nm (%.0f times the thickest start, at least %.0f)",
                      f.thickness_max_nm, b.thickness_max_nm, kThicknessFactor, kThicknessFloorNm);
    else return {};
    return text;
}

FlowGuard::FlowGuard(const FluidGrid& grid, const FluidParams& params, const FilmFigures& start)
    : grid_(grid), params_(params), bounds_(flowBounds(start)) {}

void FlowGuard::check(const FilmFigures& figures, uint64_t step) const {
    if (const std::string problem = flowBoundsProblem(figures, bounds_); !problem.empty())
        throw FlowDiverged("the flow diverged by step " + std::to_string(step) + ": " + problem);
}

void FlowGuard::afterStep(FluidSolver& solver, const StepReport& report, uint64_t step, bool now) {
    const char* nonfinite = !std::isfinite(report.residual) ? "its pressure solve's residual"
                            : !std::isfinite(report.volume_before_correction) ? "its film volume" : nullptr;
    if (nonfinite) throw FlowDiverged("the flow diverged by step " + std::to_string(step) + ": " + nonfinite + " is not finite");
    if (now || step % kEvery == 0) check(filmFigures(grid_, params_, solver.state().cells), step);
}

} // namespace bubble
