#include "fluid/cpu_solver.h"

#include <algorithm>
#include <cmath>

namespace bubble {

using namespace bubble::gpu;
using glm::clamp;
using glm::dot;
using glm::exp;
using glm::floor;
using glm::max;
using glm::min;
using glm::mix;

// The shared kernels compiled as C++: the accessors read the grid and the solver's arrays.
// Two instantiations of the Laplacian: on the pressure (float) and on the state (vec4).
struct KernelArrays {
    const FluidGrid* grid = nullptr;
    const vec4* state = nullptr;
    const vec4* state_b = nullptr;
    const vec4* state_c = nullptr;
    const float* pressure = nullptr;
    const float* rhs = nullptr;
};

#define STATE(i) a.state[i]
#define STATE_B(i) a.state_b[i]
#define STATE_C(i) a.state_c[i]
#define PRESSURE(i) a.pressure[i]
#define RHS(i) a.rhs[i]
#define CELL_POS(i) a.grid->cell_pos[i]
#define CELL_INV(i) a.grid->cell_inv[i]
#define CELL_PU(i) a.grid->cell_pu[i]
#define CELL_PV(i) a.grid->cell_pv[i]
#define FACE_U(i) a.grid->face_u[i]
#define FACE_V(i) a.grid->face_v[i]
#define CORNER(i) a.grid->corner[i]
#define EDGES(p) a.grid->edges[p]
#define GHOST_SOURCE(k) a.grid->sources[k]

struct ScalarKernels {
    KernelArrays a;
#define FIELD(i) a.pressure[i]
#define FIELD_B(i) a.rhs[i]
#define FIELD_T float
#include "common/fluid_kernels.h"
#undef FIELD
#undef FIELD_B
#undef FIELD_T
};

struct VectorKernels {
    KernelArrays a;
#define BUBBLE_FIELD_VEC4
#define FIELD(i) a.state[i]
#define FIELD_B(i) a.state_b[i]
#define FIELD_T vec4
#include "common/fluid_kernels.h"
#undef FIELD
#undef FIELD_B
#undef FIELD_T
#undef BUBBLE_FIELD_VEC4
};

struct CpuFluidSolver::Kernels {
    ScalarKernels scalar;
    VectorKernels vector;
    void bind(const FluidGrid& g, const vec4* state, const vec4* state_b, const float* pressure, const float* rhs) {
        scalar.a = vector.a = {&g, state, state_b, nullptr, pressure, rhs};
    }
};

PassCoefficients passCoefficients(const FluidGrid& grid, const FluidParams& params, const FluidState& state,
                                  const StepInput& input) {
    PassCoefficients c;
    FluidPush& p = c.push;
    p.gravity = vec4(glm::vec3(grid.gravity_direction), float(params.gravity));
    p.n = grid.n;
    p.patches = grid.patches;
    p.dt = float(params.dt);
    const double h_mean = grid.area > 0 ? state.volume_target / grid.area : 0.0;
    p.h_reference = params.seed_faithful ? 0.0f : float(h_mean);
    p.buoyancy = params.seed_faithful ? 0.0f : float(params.buoyancy);
    p.kappa_dt = vec4(float(params.viscosity * params.dt), float(params.viscosity * params.dt),
                      float(params.thickness_diffusion * params.dt), float(params.thickness_diffusion * params.dt));
    p.splat_count = uint(std::min<size_t>(input.splats.size(), BUBBLE_FLUID_MAX_SPLATS));
    for (uint k = 0; k < p.splat_count; ++k) {
        p.splat_pos[k] = vec4(input.splats[k].position, input.splats[k].radius);
        p.splat_force[k] = vec4(input.splats[k].force, 0.0f);
    }
    // Flux = kappa h^3 (gravity . tangent): scaled so the mean film drains at `drainage`.
    c.drain_kappa = (params.seed_faithful || h_mean <= 0)
                        ? 0.0f
                        : float(params.drainage * params.gravity / (h_mean * h_mean));
    return c;
}

CpuFluidSolver::CpuFluidSolver(const FluidGrid& grid, const FluidParams& params)
    : grid_(grid), params_(params), k_(std::make_unique<Kernels>()) {
    setState(initialFluidState(grid, params));
}

CpuFluidSolver::~CpuFluidSolver() = default;

void CpuFluidSolver::setState(const FluidState& state) {
    state_ = state;
    scratch_a_.assign(state.cells.size(), vec4(0));
    scratch_b_ = scratch_a_;
    before_projection_ = scratch_a_;
    rhs_.assign(state.cells.size(), 0.0f);
}

FluidState CpuFluidSolver::state() { return state_; }

void CpuFluidSolver::fillGhosts(std::vector<vec4>& cells) {
    k_->bind(grid_, cells.data(), nullptr, state_.pressure.data(), rhs_.data());
    for (const auto& e : grid_.ghosts) cells[e.ghost] = k_->scalar.ghostValue(e);
}

void CpuFluidSolver::fillPressureGhosts() {
    k_->bind(grid_, nullptr, nullptr, state_.pressure.data(), rhs_.data());
    for (const auto& e : grid_.ghosts) state_.pressure[e.ghost] = k_->scalar.ghostScalar(e);
}

template <typename F> void forEachInterior(const FluidGrid& g, F&& f) {
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < int(g.n); ++y)
            for (int x = 0; x < int(g.n); ++x) f(int(p), x, y, int(g.index(int(p), x, y)));
}

void CpuFluidSolver::forces(const FluidPush& push) {
    fillGhosts(state_.cells);
    k_->bind(grid_, state_.cells.data(), nullptr, nullptr, nullptr);
    forEachInterior(grid_, [&](int, int, int, int i) { state_.cells[size_t(i)] = k_->scalar.addForces(push, i); });
}

void CpuFluidSolver::advect(const FluidPush& push) {
    fillGhosts(state_.cells);
    k_->bind(grid_, state_.cells.data(), nullptr, nullptr, nullptr);
    forEachInterior(grid_, [&](int p, int x, int y, int i) { scratch_a_[size_t(i)] = k_->scalar.advect(grid_.n, push.dt, p, x, y); });
    if (params_.maccormack) {
        fillGhosts(scratch_a_); // hat, stepped back into scratch_b_
        k_->bind(grid_, scratch_a_.data(), nullptr, nullptr, nullptr);
        forEachInterior(grid_, [&](int p, int x, int y, int i) { scratch_b_[size_t(i)] = k_->scalar.advect(grid_.n, -push.dt, p, x, y); });
        std::vector<vec4> corrected(state_.cells.size(), vec4(0));
        k_->bind(grid_, state_.cells.data(), scratch_a_.data(), nullptr, nullptr);
        k_->scalar.a.state_c = scratch_b_.data();
        forEachInterior(grid_, [&](int, int, int, int i) { corrected[size_t(i)] = k_->scalar.maccormackCorrect(grid_.n, i); });
        scratch_a_ = std::move(corrected);
    }
    std::swap(state_.cells, scratch_a_);
}

void CpuFluidSolver::diffuse(const FluidPush& push) {
    if (params_.diffusion_iterations <= 0 || (push.kappa_dt == vec4(0.0f))) return;
    fillGhosts(state_.cells);
    scratch_b_ = state_.cells; // b
    std::vector<vec4>* x = &state_.cells;
    std::vector<vec4>* y = &scratch_a_;
    for (int it = 0; it < params_.diffusion_iterations; ++it) {
        if (it > 0) fillGhosts(*x);
        k_->bind(grid_, x->data(), scratch_b_.data(), nullptr, nullptr);
        forEachInterior(grid_, [&](int, int, int, int i) { (*y)[size_t(i)] = k_->vector.diffuseJacobi(grid_.n, push.kappa_dt, i); });
        std::swap(x, y);
    }
    if (x != &state_.cells) std::swap(state_.cells, *x);
}

void CpuFluidSolver::project(const FluidPush& push) {
    fillGhosts(state_.cells);
    before_projection_ = state_.cells;
    k_->bind(grid_, state_.cells.data(), nullptr, state_.pressure.data(), rhs_.data());
    double b2 = 0;
    forEachInterior(grid_, [&](int, int, int, int i) {
        const float b = -k_->scalar.netFlux(grid_.n, i) / float(grid_.n);
        rhs_[size_t(i)] = b;
        b2 += double(b) * b;
    });
    report_.pressure_iterations = 0;
    report_.residual = b2 > 0 ? 1.0 : 0.0;
    const int half = int(grid_.n / 2);
    auto residual = [&] {
        k_->bind(grid_, nullptr, nullptr, state_.pressure.data(), rhs_.data());
        double r2 = 0;
        forEachInterior(grid_, [&](int, int, int, int i) {
            const float r = rhs_[size_t(i)] - k_->scalar.applyLaplacianForm(grid_.n, i);
            r2 += double(r) * r;
        });
        return b2 > 0 ? std::sqrt(r2 / b2) : 0.0;
    };
    // Chunks of 8 iterations (4 colours, the pressure ghosts after each), the residual checked after
    // each chunk, as the GPU does with its indirect dispatches.
    fillPressureGhosts();
    bool done = b2 <= 0;
    while (!done) {
        for (int it = 0; it < 8; ++it) {
            for (uint colour = 0; colour < 4; ++colour) {
                k_->bind(grid_, nullptr, nullptr, state_.pressure.data(), rhs_.data());
                for (uint32_t p = 0; p < grid_.patches; ++p)
                    for (int yy = 0; yy < half; ++yy)
                        for (int xx = 0; xx < half; ++xx) {
                            const int x = 2 * xx + int(colour & 1u), y = 2 * yy + int(colour >> 1u);
                            const int i = int(grid_.index(int(p), x, y));
                            state_.pressure[size_t(i)] = k_->scalar.pressureSor(grid_.n, float(sorOmega(params_, grid_.n)), x, y, i);
                        }
                fillPressureGhosts();
            }
            ++report_.pressure_iterations;
        }
        report_.residual = residual();
        done = report_.residual <= params_.residual || report_.pressure_iterations >= params_.max_pressure_iterations;
    }
    k_->bind(grid_, state_.cells.data(), nullptr, state_.pressure.data(), rhs_.data());
    forEachInterior(grid_, [&](int p, int x, int y, int i) { scratch_a_[size_t(i)] = k_->scalar.subtractGradient(grid_.n, p, x, y); });
    std::swap(state_.cells, scratch_a_);
}

void CpuFluidSolver::drain(const FluidPush& push, float kappa) {
    if (kappa <= 0) return;
    fillGhosts(state_.cells);
    k_->bind(grid_, state_.cells.data(), nullptr, nullptr, nullptr);
    forEachInterior(grid_, [&](int p, int x, int y, int i) { scratch_a_[size_t(i)] = k_->scalar.drain(grid_.n, push.dt, kappa, p, x, y); });
    std::swap(state_.cells, scratch_a_);
}

void CpuFluidSolver::correctVolume(const FluidPush& push) {
    const double volume = filmVolume(grid_, state_.cells);
    report_.volume_before_correction = volume;
    const float scale = volume > 0 ? float(state_.volume_target / volume) : 1.0f;
    const float evaporation = float(params_.evaporation);
    forEachInterior(grid_, [&](int, int, int, int i) {
        vec4& s = state_.cells[size_t(i)];
        s.z = std::max(s.z * scale - evaporation * push.dt, 0.0f);
    });
    if (evaporation > 0) state_.volume_target = filmVolume(grid_, state_.cells);
}

void CpuFluidSolver::runPass(FluidPass pass, const StepInput& input) {
    const PassCoefficients c = passCoefficients(grid_, params_, state_, input);
    switch (pass) {
    case FluidPass::Ghosts: fillGhosts(state_.cells); break;
    case FluidPass::Forces: forces(c.push); break;
    case FluidPass::Advect: advect(c.push); break;
    case FluidPass::Diffuse: diffuse(c.push); break;
    case FluidPass::Project: project(c.push); break;
    case FluidPass::Drain: drain(c.push, c.drain_kappa); break;
    case FluidPass::Volume: correctVolume(c.push); break;
    }
    fillGhosts(state_.cells);
}

StepReport CpuFluidSolver::step(const StepInput& input) {
    const PassCoefficients c = passCoefficients(grid_, params_, state_, input);
    forces(c.push);
    advect(c.push);
    diffuse(c.push);
    project(c.push);
    drain(c.push, c.drain_kappa);
    correctVolume(c.push);
    fillGhosts(state_.cells);
    state_.steps += 1;
    state_.time += params_.dt;
    return report_;
}

std::pair<double, double> measureDivergence(const FluidGrid& grid, const std::vector<glm::vec4>& before_projection,
                                            const std::vector<float>& pressure) {
    ScalarKernels k;
    k.a = {&grid, before_projection.data(), nullptr, nullptr, pressure.data(), nullptr};
    double before = 0, after = 0;
    forEachInterior(grid, [&](int, int, int, int i) {
        before = std::max(before, double(std::abs(float(grid.n) * k.netFlux(grid.n, i) / grid.cell_pos[size_t(i)].w)));
        after = std::max(after, double(std::abs(k.projectedDivergence(grid.n, i))));
    });
    return {before, after};
}

std::pair<double, double> CpuFluidSolver::divergenceBeforeAfter() {
    return measureDivergence(grid_, before_projection_, state_.pressure);
}

} // namespace bubble
