#pragma once
// The CPU reference: the same passes as the GPU solver, the same kernel code, one thread.
#include "fluid/fluid_solver.h"
#include "fluid/multigrid_schedule.h"

#include <memory>

namespace bubble {

// Max |div| over interior cells of a velocity before its projection, and of the projected face
// fluxes after it (with the solve's pressure), both from the shared kernels.
std::pair<double, double> measureDivergence(const FluidGrid& grid, const std::vector<glm::vec4>& before_projection,
                                            const std::vector<float>& pressure);

// The coarsest multigrid level's solve: the spectral radius of its damped Jacobi sweep (for
// the Chebyshev weights) and the sweeps that leave `tolerance` of the error; sets
// grid.coarse_rho and grid.coarse_sweeps. buildFluidGrid calls it.
void planCoarseSolve(FluidGrid& grid, double smoother_weight, double tolerance);

class CpuFluidSolver : public FluidSolver {
public:
    CpuFluidSolver(const FluidGrid& grid, const FluidParams& params);
    ~CpuFluidSolver() override;
    void setState(const FluidState& state) override;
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
    std::unique_ptr<Kernels> k_;
    StepReport report_;

    int planeOffset(uint32_t plane) const;
    void fillGhosts(std::vector<glm::vec4>& cells);
    void vCycle();
    void advectInto(std::vector<glm::vec4>& out, float dt, const gpu::FluidPush* forces);
    void advect(const gpu::FluidPush& push); // and the forces
    void diffuse(const PassCoefficients& c);
    void project(const gpu::FluidPush& push, float drain_kappa); // and the drainage
    void correctVolume(const PassCoefficients& c);
};

} // namespace bubble
