#pragma once
// The bounds a flowing film stays within. Past them a step has diverged (an operator the
// solver cannot solve, a time step past its stability), and what it computed is an error, not
// a figure: simulate, render and export stop with it, the viewer stops the flow.
#include "fluid/fluid_solver.h"

#include <stdexcept>
#include <string>

namespace bubble {

struct FlowBounds {
    double thickness_max_nm = 0;     // the larger of 1000 x the starting maximum and 10^7 nm (1 cm)
    double kinetic_energy_max_j = 0; // the starting film's whole mass moving at 340 m/s
};
FlowBounds flowBounds(const FilmFigures& start);

// What left the bounds ("its kinetic energy 1.9e+12 J is above ..."), empty where nothing did.
std::string flowBoundsProblem(const FilmFigures& figures, const FlowBounds& bounds);

// A runtime failure (exit 1) naming the step and the quantity.
class FlowDiverged : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Watches a run's flow steps: every step's own report (finite residual and volume, free), and
// the state's figures every kEvery steps (one readback of the state), when `now` asks (before a
// burst begins from the film, say) or whenever they are at hand.
class FlowGuard {
public:
    static constexpr uint64_t kEvery = 10;
    FlowGuard(const FluidGrid& grid, const FluidParams& params, const FilmFigures& start);
    // After the run's step `step` (counted from the run's start, a checkpoint's steps included).
    void afterStep(FluidSolver& solver, const StepReport& report, uint64_t step, bool now = false);
    void check(const FilmFigures& figures, uint64_t step) const;
    const FlowBounds& bounds() const { return bounds_; }

private:
    const FluidGrid& grid_;
    const FluidParams& params_;
    FlowBounds bounds_;
};

} // namespace bubble
