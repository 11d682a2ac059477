#pragma once
// One interface for the CPU reference and the GPU solver, so tests swap one for the other.
// Both run the same passes in the same order with the kernels of common/fluid_kernels.h.
#include "fluid/fluid_state.h"
#include "fluid/step_plan.h"

#include <array>

namespace bubble {

struct StepReport {
    int pressure_cycles = 0;  // multigrid V-cycles
    double residual = 0;      // relative, of the last pressure solve
    double volume_before_correction = 0;
};

// The passes of one step, for tests that check them one by one. Advect also applies the forces
// (stirring, buoyancy) to what it has carried; Project also drains the film (drainage reads only
// thickness, which the projection leaves alone).
enum class FluidPass { Ghosts, Advect, Diffuse, Project, Volume };

class FluidSolver {
public:
    virtual ~FluidSolver() = default;
    virtual void setState(const FluidState& state) = 0;
    virtual FluidState state() = 0;
    // One full time step.
    virtual StepReport step(const StepInput& input) = 0;
    // A single pass on the current state (the step's other passes not run).
    virtual void runPass(FluidPass pass, const StepInput& input) = 0;
    // After a step: max |div| of the velocity before the projection, and of the projected face
    // fluxes after it, over the interior cells.
    virtual std::pair<double, double> divergenceBeforeAfter() = 0;
    // The grid the solver was made on has a new geometry (rebuildFluidGeometry: the surface
    // moved, the topology stayed): what the solver holds of it is taken again, and the film
    // operator's coarser levels are rebuilt at the next step.
    virtual void geometryChanged() = 0;
};

} // namespace bubble
