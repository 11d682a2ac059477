#pragma once
// The CPU reference: the same passes as the GPU solver, the same kernel code, one thread.
#include "fluid/fluid_solver.h"
#include "fluid/multigrid_schedule.h"

#include <memory>

namespace bubble {

// Max |div| over interior cells of a velocity before its projection, and of the projected face
// fluxes after it (with the solve's pressure), both from the shared kernels.
// The film's (params.model chemomechanical): of b, and of the velocity after its update.
std::pair<double, double> measureDivergence(const FluidGrid& grid, const FluidParams& params,
                                            const std::vector<glm::vec4>& before_projection, const std::vector<float>& pressure);

// The coarsest multigrid level's solve: the spectral radius of its damped Jacobi sweep (for
// the Chebyshev weights) and the sweeps that leave `tolerance` of the error; sets
// grid.coarse_rho and grid.coarse_sweeps. buildFluidGrid calls it.
// The aggregate levels' operator entries (FluidGrid::aggregates' values, in `words`) from the
// patches' levels' operator `op`, level by level, as the GPU's Galerkin passes build them.
void buildAggregateOperators(const FluidGrid& grid, const std::vector<glm::vec4>& op, std::vector<uint32_t>& words);

void planCoarseSolve(FluidGrid& grid, double smoother_weight, double tolerance);

// The spectral radius of the implicit diffusion's Jacobi sweep with every component diffusing
// at kappa_dt (diffusivity times dt, scene units^2), from Lanczos iterations of the sweep
// itself as the CPU reference runs it, ghosts and their rotations included; they stop early
// once past `ceiling`. The estimate rises towards the radius from below; Chebyshev weights
// from any value under 1 still damp every mode.
double diffusionSweepRadius(const FluidGrid& grid, double kappa_dt, double ceiling = 1.0);
// An upper bound of that radius from the stencils alone, one pass over the cells: what a grid
// whose geometry moves every step takes (FluidTopology::moving), where measuring it each time
// would cost more than the step.
double diffusionSweepRadiusBound(const FluidGrid& grid, double kappa_dt);

class CpuFluidSolver : public FluidSolver {
public:
    CpuFluidSolver(const FluidGrid& grid, const FluidParams& params);
    ~CpuFluidSolver() override;
    void setState(const FluidState& state) override;
    void geometryChanged() override;
    FluidState state() override;
    StepReport step(const StepInput& input) override;
    void runPass(FluidPass pass, const StepInput& input) override;
    std::pair<double, double> divergenceBeforeAfter() override;

    struct Kernels;

private:
    const FluidGrid& grid_;
    FluidParams params_;
    MultigridSchedule schedule_;
    FluidState state_;
    std::vector<glm::vec4> scratch_a_, scratch_b_, scratch_c_, before_projection_;
    std::vector<float> rhs_, pressure_a_, pressure_b_; // every multigrid level
    std::vector<glm::vec4> operator_, cell_coefficients_; // the multigrid's operator and the film's coefficients, every level
    std::vector<uint32_t> aggregates_; // the aggregate levels' tables, with the operator's entries
    FilmCoarseLevels film_coarse_;
    std::vector<uint32_t> film_of_patch_;
    std::unique_ptr<Kernels> k_;
    StepReport report_;

    int planeOffset(uint32_t plane) const;
    void fillGhosts(std::vector<glm::vec4>& cells);
    double vCycle();
    double residualNorm2() const;
    void advectInto(std::vector<glm::vec4>& out, float dt, const PassCoefficients* forces);
    void advect(const PassCoefficients& c); // and the forces
    void diffuse(const PassCoefficients& c);
    void project(const PassCoefficients& c); // and the drainage, or the film's surfactant solve and update
    void correctVolume(const PassCoefficients& c);
};

} // namespace bubble
