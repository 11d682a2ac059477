#pragma once
// One interface for the CPU reference and the GPU solver, so tests swap one for the other.
// Both run the same passes in the same order with the kernels of common/fluid_kernels.h.
#include "fluid/fluid_state.h"

#include <array>

namespace bubble {

// A force splat at a surface point (the viewer's mouse drag, or a scripted stir).
struct Splat {
    glm::vec3 position;  // world
    float radius;        // world
    glm::vec3 force;     // world, per unit mass: the drag direction times strength
};

struct StepInput {
    std::vector<Splat> splats; // at most BUBBLE_FLUID_MAX_SPLATS per step
};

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
};

// The per-pass coefficients both solvers use (so they cannot drift apart).
struct PassCoefficients {
    gpu::FluidPush push{};
    float drain_kappa = 0;
    std::vector<float> diffusion_weights; // per sweep of the implicit diffusion (diffusionWeights)
};
PassCoefficients passCoefficients(const FluidGrid& grid, const FluidParams& params, const FluidState& state,
                                  const StepInput& input);

// The implicit diffusion's Chebyshev-accelerated Jacobi sweeps on this grid with these
// parameters: one weight per sweep (the first 1, plain Jacobi).
std::vector<float> diffusionWeights(const FluidGrid& grid, const FluidParams& params);

// The push constants of a multigrid pass of `kind` (kMultigridSmooth, ...) on `level`; a
// restriction reads the finer level besides, a prolongation the coarser.
gpu::MultigridPush multigridPush(const FluidGrid& grid, const FluidParams& params, int level, uint32_t kind);

} // namespace bubble
