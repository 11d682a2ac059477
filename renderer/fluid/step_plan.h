#pragma once
// The plan of a flow step that the CPU reference and the GPU solver both follow, so they cannot
// drift apart: the per-pass coefficients and push constants, the implicit diffusion's sweep
// weights, and the multigrid passes' push constants.
#include "fluid/fluid_state.h"

#include <array>
#include <vector>

namespace bubble {

// A force splat at a surface point (the viewer's mouse drag, or a scripted stir).
struct Splat {
    glm::vec3 position;  // world
    float radius;        // world
    glm::vec3 force;     // world, per unit mass: the drag direction times strength
    int film = -1;       // the only film it stirs (FluidParams::films), -1: every film
};

struct StepInput {
    std::vector<Splat> splats; // at most BUBBLE_FLUID_MAX_SPLATS per step
};

// The per-pass coefficients both solvers use (so they cannot drift apart).
struct PassCoefficients {
    gpu::FluidPush push{};
    gpu::FilmConstants film{}; // into the control buffer, with the planes' coefficients
    std::array<gpu::AirWave, BUBBLE_AIR_WAVES> air{}; // and the air flow's waves
    std::array<gpu::StatePlaneCoefficients, BUBBLE_STATE_PLANES> planes{}; // from the field table
    float drain_kappa = 0;
    std::vector<float> diffusion_weights; // per sweep of the implicit diffusion (diffusionWeights)
};
PassCoefficients passCoefficients(const FluidGrid& grid, const FluidParams& params, const FluidState& state,
                                  const StepInput& input);

// The ambient air flow's waves for these settings: directions, wavelengths (about the eddy
// size), frequencies and phases from the seed; amplitudes that give it an RMS speed of
// air_flow (|n x d cos|^2 averages 1/3 over directions and phases).
std::array<gpu::AirWave, BUBBLE_AIR_WAVES> airWaves(const FluidParams& params);

// The push's mode for the advection's forces: Stam's or the film's (advect.comp).
uint32_t forcesMode(const FluidParams& params);

// The implicit diffusion's Chebyshev-accelerated Jacobi sweeps on this grid with these
// parameters: one weight per sweep (the first 1, plain Jacobi); none where no field of the
// table diffuses (its diffusivities are the viscosity and the thickness diffusion).
std::vector<float> diffusionWeights(const FluidGrid& grid, const FluidParams& params);

// The Jacobi radius those weights are for: the sweep's own at the larger diffusivity
// (diffusionSweepRadius, measured once per grid geometry and rung of it; on a moving grid its
// bound, diffusionSweepRadiusBound), at most 0.99; 0 where nothing diffuses.
double diffusionRadius(const FluidGrid& grid, const FluidParams& params);

// The film's operator on the coarser multigrid levels is the V-cycle's coarse correction only:
// the grid's own operator, built anew every step, is what the solve's residual is measured
// with. So the coarser levels' cell coefficients are restricted from the grid's (and their
// operators built) every kFilmCoarseInterval steps of the run's step count, and kept in
// between; a solve that finds them stale (the film changed fast) or goes on past two cycles
// (fluid.h's rebuildsCoarseFilmLevels) has them restricted from the step's own before its next cycle,
// once. That takes the restriction's and the coarser operators' dispatches off three steps in
// four. The coefficients belong to the state
// (FluidState::coarse_film_coefficients), so a run resumed from a checkpoint builds the same.
inline constexpr uint64_t kFilmCoarseInterval = 4;

// What a step does with the film operator's coarser levels before its V-cycles; both solvers
// keep one of these.
struct FilmCoarseLevels {
    enum Work {
        Keep,     // use them as they are
        Build,    // their operators from the cell coefficients held (after a resume)
        Restrict, // their cell coefficients restricted from the grid's, then their operators
    };
    bool coefficients_held = false; // their cell coefficients, restricted at some step
    bool built = false;             // their operators, from those
    Work next(uint64_t step) {
        const Work work = !coefficients_held || step % kFilmCoarseInterval == 0 ? Restrict : built ? Keep : Build;
        coefficients_held = built = true;
        return work;
    }
};

// The push constants of a multigrid pass of `kind` (kMultigridSmooth, ...) on `level`; a
// restriction reads the finer level besides, a prolongation the coarser.
gpu::MultigridPush multigridPush(const FluidGrid& grid, const FluidParams& params, int level, uint32_t kind);

// Chebyshev-accelerated Jacobi of spectral radius rho leaves at most 2 r^k / (1 + r^2k) of the
// first guess's error after k sweeps, r = rho / (1 + sqrt(1 - rho^2)).
double chebyshevErrorBound(double rho, int sweeps);

// The sweeps that leave at most `tolerance` of it, from 1 up to `max_sweeps`.
int chebyshevSweeps(double rho, double tolerance, int max_sweeps);

// The weights of Chebyshev semi-iteration on Jacobi sweeps of spectral radius rho (Golub and
// Varga), x_k+1 = w_k+1 (J(x_k) - x_k-1) + x_k-1: w_1 = 1 (plain Jacobi), w_2 = 2 / (2 - rho^2),
// then w_k+1 = 1 / (1 - rho^2 w_k / 4). Any rho in (0, 1) damps every mode it bounds; the
// nearer the true radius, the faster.
double chebyshevWeight(double rho, uint32_t k, double previous);

} // namespace bubble
