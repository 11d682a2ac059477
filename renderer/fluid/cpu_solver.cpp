#include "fluid/cpu_solver.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bubble {

using namespace bubble::gpu;
using glm::clamp;
using glm::dot;
using glm::exp;
using glm::floor;
using glm::max;
using glm::min;
using glm::mix;
using glm::cos;
using glm::sin;
using glm::sqrt;
using glm::cross;
using glm::normalize;
using glm::abs; // not C's int abs: the kernels take the absolute value of floats

// The shared kernels compiled as C++, as members of one struct whose accessors
// (fluid_access.h) read the grid and the solver's arrays.
struct KernelArrays {
    const FluidGrid* grid = nullptr;
    const vec4* state = nullptr;
    const vec4* state_b = nullptr;
    const vec4* state_c = nullptr;
    const float* pressure = nullptr; // the pressure, or the multigrid's iterate
    float* rhs = nullptr;            // restrictions write coarse levels' right-hand sides
    const vec4* op = nullptr;        // the multigrid's operator, every level
    const vec4* cell_coefficients = nullptr; // the film's, every level
    const AirWave* air = nullptr;            // the air flow's waves
    const uint32_t* film_of_patch = nullptr; // FluidParams::films's film of each patch
    uint32_t* aggregates = nullptr;          // the aggregate levels' tables and operator entries
};

struct CpuFluidSolver::Kernels {
    KernelArrays a;
#include "common/fluid_access.h"
#include "common/film_kernels.h"
#include "common/multigrid_kernels.h"
    // The operator stays bound: it changes only when the film's solve builds it.
    void bind(const FluidGrid& g, const vec4* state, const vec4* state_b, const float* pressure, float* rhs) {
        a.grid = &g;
        a.state = state;
        a.state_b = state_b;
        a.state_c = nullptr;
        a.pressure = pressure;
        a.rhs = rhs;
    }
};

using Kernels = CpuFluidSolver::Kernels;
using MultigridItem = Kernels::MultigridItem;
using PatchPoint = Kernels::PatchPoint;

vec4 Kernels::loadState(int i) { return a.state[i]; }
vec4 Kernels::loadStateB(int i) { return a.state_b[i]; }
vec4 Kernels::loadStateC(int i) { return a.state_c[i]; }
float Kernels::loadPressure(int i) { return a.pressure[i]; }
float Kernels::loadIterate(int i) { return a.pressure[i]; }
float Kernels::loadRhs(int i) { return a.rhs[i]; }
void Kernels::storeRhs(int i, float value) { a.rhs[i] = value; }
vec4 Kernels::loadCellPosition(int i) { return a.grid->cell_pos[size_t(i)]; }
uint Kernels::loadCellFilm(int i) { return a.film_of_patch[uint(i) / uint(fluidCellsPerPatch(a.grid->n))]; }
vec4 Kernels::loadCellInverseMetric(int i) { return a.grid->cell_inv[size_t(i)]; }
vec4 Kernels::loadCellTangentU(int i) { return a.grid->cell_pu[size_t(i)]; }
vec4 Kernels::loadCellTangentV(int i) { return a.grid->cell_pv[size_t(i)]; }
vec4 Kernels::loadFaceU(int i) { return a.grid->face_u[size_t(i)]; }
vec4 Kernels::loadFaceV(int i) { return a.grid->face_v[size_t(i)]; }
vec4 Kernels::loadStencil(int i) { return a.grid->coef[size_t(i)]; }
vec4 Kernels::loadOperator(int i) { return a.op[i]; }
vec4 Kernels::loadCellCoefficients(int i) { return a.cell_coefficients[i]; }
AirWave Kernels::loadAirWave(uint k) { return a.air[k]; }
uint Kernels::passMode(FluidPush pc) { return pc.mode; }
uint Kernels::splatCount(FluidPush pc) { return pc.splat_count; }
uvec4 Kernels::loadPatchEdges(int patch_id) { return a.grid->edges[size_t(patch_id)]; }
GhostEntry Kernels::loadGhostEntry(uint k) { return a.grid->ghosts[k]; }
GhostSource Kernels::loadGhostSource(uint k) { return a.grid->sources[k]; }
uint Kernels::loadAggregateWord(uint k) { return a.aggregates[k]; }
void Kernels::storeAggregateWord(uint k, uint value) { a.aggregates[k] = value; }

CpuFluidSolver::CpuFluidSolver(const FluidGrid& grid, const FluidParams& params)
    : grid_(grid), params_(params), schedule_(buildMultigridSchedule(grid, grid.multigridLevelCount() - 1)),
      operator_(grid.laplacian_operator), cell_coefficients_(grid.allLevelsCellCount(), vec4(0)),
      aggregates_(grid.aggregates), k_(std::make_unique<Kernels>()) {
    k_->a.op = operator_.data();
    k_->a.aggregates = aggregates_.data();
    k_->a.cell_coefficients = cell_coefficients_.data();
    film_of_patch_ = filmOfPatch(params, grid.patches);
    k_->a.film_of_patch = film_of_patch_.data();
    setState(initialFluidState(grid, params));
}

CpuFluidSolver::~CpuFluidSolver() = default;

void CpuFluidSolver::geometryChanged() {
    schedule_ = buildMultigridSchedule(grid_, grid_.multigridLevelCount() - 1); // the coarsest solve's sweeps are the geometry's
    operator_ = grid_.laplacian_operator;
    aggregates_ = grid_.aggregates;
    k_->a.op = operator_.data();
    k_->a.aggregates = aggregates_.data();
    film_coarse_ = {};
}

void CpuFluidSolver::setState(const FluidState& state) {
    if (state.cells.size() != stateSize(grid_)) throw std::invalid_argument("CpuFluidSolver::setState: wrong size");
    const size_t coarse_first = grid_.cellCount();
    if (!state.coarse_film_coefficients.empty() && state.coarse_film_coefficients.size() != grid_.coarseLevelsCellCount())
        throw std::invalid_argument("CpuFluidSolver::setState: wrong film coefficient size");
    state_ = state;
    resumeFilmTargets(state_, grid_, params_);
    state_.coarse_film_coefficients.clear(); // held in cell_coefficients_
    for (size_t i = 0; i < state.coarse_film_coefficients.size(); ++i)
        cell_coefficients_[coarse_first + i] = vec4(state.coarse_film_coefficients[i], 0.0f, 0.0f);
    film_coarse_ = {!state.coarse_film_coefficients.empty(), false};
    scratch_a_.assign(state.cells.size(), vec4(0));
    scratch_b_ = scratch_c_ = before_projection_ = scratch_a_;
    rhs_.assign(grid_.multigridUnknownCount(), 0.0f);
    pressure_a_.assign(grid_.multigridUnknownCount(), 0.0f);
    pressure_b_ = pressure_a_;
    fillGhosts(state_.cells); // what is drawn before the first step has no seams
}

FluidState CpuFluidSolver::state() {
    FluidState s = state_;
    if (film_coarse_.coefficients_held)
        for (size_t i = grid_.cellCount(); i < grid_.allLevelsCellCount(); ++i)
            s.coarse_film_coefficients.emplace_back(cell_coefficients_[i].x, cell_coefficients_[i].y);
    return s;
}

int CpuFluidSolver::planeOffset(uint32_t plane) const { return statePlaneOffset(grid_.n, grid_.patches, plane); }

namespace {

// Every plane's ghost cells of `cells` from their sources (k is bound to them).
void fillStateGhosts(Kernels& k, const FluidGrid& grid, std::vector<vec4>& cells) {
    k.bind(grid, cells.data(), nullptr, nullptr, nullptr);
    for (uint32_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane) {
        const int offset = statePlaneOffset(grid.n, grid.patches, plane);
        for (size_t g = 0; g < grid.ghostCount(); ++g)
            cells[grid.ghosts[g].ghost + size_t(offset)] = k.ghostValue(grid.ghosts[g], offset, plane == 0);
    }
}

// The start vectors' noise, in [-0.5, 0.5): a 64-bit LCG's top 24 bits.
float centredNoise(uint64_t& state) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return float(state >> 40) / float(1 << 24) - 0.5f;
}

} // namespace

void CpuFluidSolver::fillGhosts(std::vector<vec4>& cells) { fillStateGhosts(*k_, grid_, cells); }

// A multigrid pass over one level, as the GPU runs it: every item's target gets the mean over
// its sources of what the pass computes there, written to `out`.
// weight > 0: a Chebyshev sweep of the coarsest level, as the coarse-cycle kernel runs it.
void levelPass(Kernels& k, uint32_t kind, const MultigridPush& m, float* out, float weight = 0.0f,
               bool older_is_zero = false) {
    if (m.n == 0) { // an aggregate level: a row at a time
        for (uint r = 0; r < m.patches; ++r) {
            float value = k.aggregateRowValue(kind, m, m.ghost_first, r);
            if (weight > 0.0f) value = k.chebyshevStep(weight, value, older_is_zero ? 0.0f : out[m.base + r]);
            out[m.base + r] = value;
        }
        return;
    }
    const uint rows = multigridRows(m.n);
    for (uint p = 0; p < m.patches; ++p)
        for (uint y = 0; y < rows; ++y)
            for (uint x = 0; x < m.n; ++x) {
                const MultigridItem item = k.multigridItem(m, x, y, p);
                if (item.count == 0) continue;
                float value = k.multigridItemValue(kind, m, item);
                if (weight > 0.0f) value = k.chebyshevStep(weight, value, older_is_zero ? 0.0f : out[item.target]);
                out[item.target] = value;
            }
}

// |b - A x|^2 over the finest level's interior cells, x the bound iterate.
double CpuFluidSolver::residualNorm2() const {
    double r2 = 0;
    forEachInterior(grid_, [&](int, int, int, int i) {
        const float r = k_->multigridResidual(grid_.n, i);
        r2 += double(r) * r;
    });
    return r2;
}

// One V-cycle on pressure_a_ (level 0 holds the iterate, rhs_ level 0 the right-hand side):
// the schedule's stages, with the buffers the GPU's stages read and write. Returns what the
// GPU's last stage measures: the residual^2 of the iterate it smooths.
double CpuFluidSolver::vCycle() {
    double r2 = 0;
    for (const MultigridStage& stage : schedule_.stages) {
        const bool flipped = (stage.flags & kStageFlipped) != 0;
        k_->bind(grid_, nullptr, nullptr, flipped ? pressure_b_.data() : pressure_a_.data(), rhs_.data());
        if (&stage == &schedule_.stages.back()) r2 = residualNorm2();
        levelPass(*k_, stage.kind, multigridPush(grid_, params_, int(stage.level), stage.kind),
                  flipped ? pressure_a_.data() : pressure_b_.data(), stage.weight, (stage.flags & kStageOlderIsZero) != 0);
    }
    return r2;
}


// Every plane sampled where the velocity traces back to (the velocity's components turned),
// then the forces on the velocity where `c` is given.
void CpuFluidSolver::advectInto(std::vector<vec4>& out, float dt, const PassCoefficients* c) {
    forEachInterior(grid_, [&](int p, int x, int y, int i) {
        const PatchPoint at = k_->advectionSource(grid_.n, dt, p, x, y);
        const vec4 advected = k_->sampleAt(grid_.n, at, 0, true);
        out[size_t(i)] = c ? k_->forcesOn(c->push, c->film, advected, i) : advected;
        for (uint32_t plane = 1; plane < BUBBLE_STATE_PLANES; ++plane) {
            const int offset = planeOffset(plane);
            out[size_t(i + offset)] = k_->sampleAt(grid_.n, at, offset, false);
        }
    });
}

void CpuFluidSolver::advect(const PassCoefficients& c) {
    const FluidPush& push = c.push;
    k_->a.air = c.air.data();
    fillGhosts(state_.cells);
    k_->bind(grid_, state_.cells.data(), nullptr, nullptr, nullptr);
    advectInto(scratch_a_, push.dt, params_.maccormack ? nullptr : &c);
    if (params_.maccormack) {
        fillGhosts(scratch_a_); // hat, stepped back into scratch_b_
        k_->bind(grid_, scratch_a_.data(), nullptr, nullptr, nullptr);
        advectInto(scratch_b_, -push.dt, nullptr);
        // In place over hat: the correction reads hat and tilde only at the cell it writes (the
        // original around the departure point).
        k_->bind(grid_, state_.cells.data(), scratch_a_.data(), nullptr, nullptr);
        k_->a.state_c = scratch_b_.data();
        forEachInterior(grid_, [&](int p, int x, int y, int i) {
            const PatchPoint at = k_->advectionSource(grid_.n, push.dt, p, x, y);
            const vec4 corrected = k_->maccormackCorrect(grid_.n, at, i, 0, true);
            for (uint32_t plane = 1; plane < BUBBLE_STATE_PLANES; ++plane)
                scratch_a_[size_t(i + planeOffset(plane))] = k_->maccormackCorrect(grid_.n, at, i, planeOffset(plane), false);
            scratch_a_[size_t(i)] = k_->forcesOn(push, c.film, corrected, i);
        });
    }
    std::swap(state_.cells, scratch_a_);
}

void CpuFluidSolver::diffuse(const PassCoefficients& c) {
    const auto& weights = c.diffusion_weights;
    if (weights.empty()) return;
    fillGhosts(state_.cells);
    // b stays in scratch_b_; x_k-1, x_k and x_k+1 rotate through the other three (x_0 = b), as
    // the GPU's buffers do.
    scratch_b_ = state_.cells;
    std::vector<vec4>* pool[] = {&scratch_a_, &scratch_c_, &state_.cells};
    std::vector<vec4>* older = &scratch_b_;
    std::vector<vec4>* x = &scratch_b_;
    std::vector<vec4>* next = pool[0];
    for (size_t sweep = 0; sweep < weights.size(); ++sweep) {
        if (sweep > 0) fillGhosts(*x);
        k_->bind(grid_, x->data(), scratch_b_.data(), nullptr, nullptr);
        k_->a.state_c = older->data();
        for (uint32_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane) {
            const int offset = planeOffset(plane);
            const vec4 kappa_dt = c.planes[plane].kappa_dt;
            const float weight = weights[sweep];
            vec4* out = next->data() + offset;
            forEachInterior(grid_, [&](int, int, int, int i) { out[i] = k_->diffuseChebyshev(grid_.n, kappa_dt, weight, i, offset); });
        }
        older = x;
        x = next;
        next = *std::find_if(std::begin(pool), std::end(pool), [&](auto* v) { return v != older && v != x; });
    }
    if (x != &state_.cells) std::swap(state_.cells, *x);
}

// The film's operator on `level` (on the grid, from the state, with its cell coefficients),
// where `restricted` after that level's cell coefficients from the finer level's, ghosts
// included; k is bound to the state and the coefficients.
void buildFilmLevel(Kernels& k, const FluidGrid& grid, const FilmConstants& film, size_t level, bool restricted,
                    std::vector<vec4>& op, std::vector<vec4>& cell_coefficients) {
    const MultigridPush m = multigridPush(grid, FluidParams{}, int(level), level == 0 ? kMultigridSmooth : kMultigridRestrict);
    if (restricted)
        for (uint p = 0; p < m.patches; ++p)
            for (uint y = 0; y < multigridRows(m.n); ++y)
                for (uint x = 0; x < m.n; ++x) {
                    const MultigridItem item = k.multigridItem(m, x, y, p);
                    if (item.count > 0) cell_coefficients[size_t(item.target)] = k.filmCoefficientsItem(m, item);
                }
    for (int p = 0; p < int(m.patches); ++p)
        for (int y = 0; y <= int(m.n); ++y)
            for (int x = 0; x <= int(m.n); ++x) {
                const size_t i = size_t(int(m.base) + fluidIndex(m.n, p, x, y));
                op[i] = k.filmOperator(m, film, p, x, y);
                if (level == 0 && x < int(m.n) && y < int(m.n)) cell_coefficients[i] = k.filmCellCoefficients(m.n, film, int(i));
            }
}

void bindFilm(Kernels& k, const FluidGrid& grid, const vec4* state, std::vector<vec4>& cell_coefficients) {
    k.bind(grid, state, nullptr, nullptr, nullptr);
    k.a.cell_coefficients = cell_coefficients.data();
}

// The film's coarser levels' operators, their cell coefficients first restricted from the
// grid's where `restricted` (as the GPU's gated rebuild within the solve does).
// The aggregate levels' operators follow the patches' coarsest level's (where `aggregates`).
void buildCoarseFilmLevels(Kernels& k, const FluidGrid& grid, const FilmConstants& film, const vec4* state,
                           std::vector<vec4>& op, std::vector<vec4>& cell_coefficients, bool restricted,
                           std::vector<uint32_t>* aggregates) {
    bindFilm(k, grid, state, cell_coefficients);
    for (size_t l = 1; l < grid.levels.size(); ++l) buildFilmLevel(k, grid, film, l, restricted, op, cell_coefficients);
    if (aggregates) buildAggregateOperators(grid, op, *aggregates);
}

// The film's operator on the grid (and its cell coefficients), then on the coarser levels what
// `work` says.
void buildFilmOperator(Kernels& k, const FluidGrid& grid, const FilmConstants& film, const vec4* state,
                       std::vector<vec4>& op, std::vector<vec4>& cell_coefficients, FilmCoarseLevels::Work work,
                       std::vector<uint32_t>* aggregates) {
    bindFilm(k, grid, state, cell_coefficients);
    buildFilmLevel(k, grid, film, 0, false, op, cell_coefficients);
    if (work != FilmCoarseLevels::Keep)
        buildCoarseFilmLevels(k, grid, film, state, op, cell_coefficients, work == FilmCoarseLevels::Restrict, aggregates);
}

void CpuFluidSolver::project(const PassCoefficients& c) {
    const FluidPush& push = c.push;
    const bool film = params_.model == FilmModel::Chemomechanical;
    fillGhosts(state_.cells);
    before_projection_ = state_.cells;
    const FilmCoarseLevels::Work coarse_work = film ? film_coarse_.next(state_.steps) : FilmCoarseLevels::Keep;
    if (film) buildFilmOperator(*k_, grid_, c.film, state_.cells.data(), operator_, cell_coefficients_, coarse_work, &aggregates_);
    // The pressure is read with the rest of projectionAround (the last step's), and not used.
    k_->bind(grid_, state_.cells.data(), nullptr, state_.pressure.data(), nullptr);
    double b2 = 0;
    forEachInterior(grid_, [&](int, int, int, int i) {
        const vec2 b = film ? k_->filmRhs(grid_.n, c.film, i) : vec2(-k_->netFlux(grid_.n, i) / float(grid_.n));
        rhs_[size_t(i)] = b.x;
        b2 += double(b.y) * b.y; // what the tolerance is relative to (divergence.comp)
    });
    // The first guess extrapolates the last two solves (ghosts included: they are copies); its
    // ghosts filled once more, then every multigrid pass keeps them current.
    for (size_t i = 0; i < state_.pressure.size(); ++i)
        pressure_a_[i] = k_->extrapolatedPressure(state_.pressure[i], state_.pressure_previous[i]);
    state_.pressure_previous = state_.pressure;
    k_->bind(grid_, nullptr, nullptr, pressure_a_.data(), rhs_.data());
    for (size_t k = 0; k < grid_.ghostCount(); ++k) pressure_a_[grid_.ghosts[k].ghost] = k_->ghostScalar(grid_.ghosts[k]);
    // V-cycles until the relative residual or the cap, checked before the first and in each
    // (of the iterate its last smoothing starts from), as the GPU does with its indirect
    // dispatches.
    report_.pressure_cycles = 0;
    report_.residual = 0;
    if (b2 > 0) {
        k_->bind(grid_, nullptr, nullptr, pressure_a_.data(), rhs_.data());
        report_.residual = std::sqrt(residualNorm2() / b2);
        bool rebuilt = coarse_work == FilmCoarseLevels::Restrict; // this step's own already
        while (report_.residual > params_.residual && report_.pressure_cycles < params_.max_pressure_cycles) {
            const double before = report_.residual;
            report_.residual = std::sqrt(vCycle() / b2);
            ++report_.pressure_cycles;
            if (film && !rebuilt && report_.residual > params_.residual && report_.pressure_cycles < params_.max_pressure_cycles &&
                rebuildsCoarseFilmLevels(float(before), float(report_.residual), uint32_t(report_.pressure_cycles))) {
                buildCoarseFilmLevels(*k_, grid_, c.film, state_.cells.data(), operator_, cell_coefficients_, true, &aggregates_);
                rebuilt = true;
            }
        }
    }
    std::copy(pressure_a_.begin(), pressure_a_.begin() + ptrdiff_t(state_.pressure.size()), state_.pressure.begin());
    k_->bind(grid_, state_.cells.data(), nullptr, state_.pressure.data(), rhs_.data());
    forEachInterior(grid_, [&](int p, int x, int y, int i) {
        scratch_a_[size_t(i)] = film ? k_->filmUpdate(grid_.n, c.film, p, x, y)
                                     : k_->projectAndDrain(grid_.n, push.dt, c.drain_kappa, p, x, y);
        for (uint32_t plane = 1; plane < BUBBLE_STATE_PLANES; ++plane)
            scratch_a_[size_t(i + planeOffset(plane))] = state_.cells[size_t(i + planeOffset(plane))];
    });
    std::swap(state_.cells, scratch_a_);
}

void CpuFluidSolver::correctVolume(const PassCoefficients& c) {
    // Each film keeps its own volume and surfactant, and evaporates at its own rate.
    const std::vector<FilmPhysics> films = filmPhysics(params_, grid_.patches);
    const std::vector<uint32_t> film_of = filmOfPatch(params_, grid_.patches);
    const std::vector<double> volumes = filmVolumes(grid_, params_, state_.cells);
    const std::vector<double> surfactants = fieldIntegrals(grid_, params_, state_.cells, "surfactant");
    std::vector<float> scale(films.size()), surfactant_scale(films.size()), evaporation(films.size());
    report_.volume_before_correction = 0;
    for (size_t f = 0; f < films.size(); ++f) {
        report_.volume_before_correction += volumes[f];
        scale[f] = volumes[f] > 0 ? float(state_.volume_targets[f] / volumes[f]) : 1.0f;
        surfactant_scale[f] = surfactants[f] > 0 ? float(state_.surfactant_targets[f] / surfactants[f]) : 1.0f;
        evaporation[f] = float(films[f].evaporation);
    }
    forEachInterior(grid_, [&](int p, int, int, int i) {
        const uint32_t f = film_of[size_t(p)];
        for (uint32_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane) {
            vec4& s = state_.cells[size_t(i + planeOffset(plane))];
            s = s * correctionFactor(c.planes[plane].correction, scale[f], surfactant_scale[f]);
            if (plane == 0) s.z = std::max(s.z - evaporation[f] * c.push.dt, 0.0f);
        }
    });
    if (anyEvaporation(params_)) state_.volume_targets = filmVolumes(grid_, params_, state_.cells);
}

void CpuFluidSolver::runPass(FluidPass pass, const StepInput& input) {
    const PassCoefficients c = passCoefficients(grid_, params_, state_, input);
    switch (pass) {
    case FluidPass::Ghosts: fillGhosts(state_.cells); break;
    case FluidPass::Advect: advect(c); break;
    case FluidPass::Diffuse: diffuse(c); break;
    case FluidPass::Project: project(c); break;
    case FluidPass::Volume: correctVolume(c); break;
    }
    fillGhosts(state_.cells);
}

StepReport CpuFluidSolver::step(const StepInput& input) {
    const PassCoefficients c = passCoefficients(grid_, params_, state_, input);
    advect(c);
    diffuse(c);
    project(c);
    correctVolume(c);
    fillGhosts(state_.cells);
    state_.steps += 1;
    state_.time += params_.dt;
    return report_;
}

std::pair<double, double> measureDivergence(const FluidGrid& grid, const FluidParams& params,
                                            const std::vector<glm::vec4>& before_projection, const std::vector<float>& pressure) {
    Kernels k;
    std::vector<vec4> op = grid.laplacian_operator, cell_coefficients(grid.allLevelsCellCount(), vec4(0));
    const bool film = params.model == FilmModel::Chemomechanical;
    const FilmConstants constants = passCoefficients(grid, params, FluidState{}, {}).film;
    if (film) buildFilmOperator(k, grid, constants, before_projection.data(), op, cell_coefficients, FilmCoarseLevels::Restrict, nullptr);
    k.a = {&grid, before_projection.data(), nullptr, nullptr, pressure.data(), nullptr, op.data(), cell_coefficients.data()};
    double before = 0, after = 0;
    forEachInterior(grid, [&](int, int, int, int i) {
        before = std::max(before, double(std::abs(float(grid.n) * k.netFlux(grid.n, i) / grid.cell_pos[size_t(i)].w)));
        after = std::max(after, double(std::abs(k.projectedDivergence(grid.n, i, film, constants))));
    });
    return {before, after};
}

void buildAggregateOperators(const FluidGrid& grid, const std::vector<vec4>& op, std::vector<uint32_t>& words) {
    Kernels k;
    k.a.grid = &grid;
    k.a.op = op.data();
    k.a.aggregates = words.data();
    for (uint a = 0; a < grid.aggregate_levels.size(); ++a)
        for (uint kind : {kMultigridGalerkinProduct, kMultigridGalerkin})
            for (uint e = 0; e < k.aggregateGalerkinEntries(kind, a); ++e) k.storeAggregateGalerkinEntry(kind, a, e);
}

void planCoarseSolve(FluidGrid& grid, double smoother_weight, double tolerance) {
    // Power iteration of the coarsest level's damped Jacobi sweep on the homogeneous problem,
    // the constant (its null mode) taken out each time: the norm ratio rises towards the
    // spectral radius from below, and any value below 1 keeps the Chebyshev sweeps damping.
    FluidParams params;
    params.smoother_weight = smoother_weight;
    const MultigridPush m = multigridPush(grid, params, grid.multigridLevelCount() - 1, kMultigridSmooth);
    Kernels k;
    k.a.op = grid.laplacian_operator.data();
    std::vector<uint32_t> words = grid.aggregates;
    k.a.aggregates = words.data();
    // The level's unknowns (a patch level's ghosts too) and each one's diagonal (0: none).
    const size_t first = m.base, count = m.n == 0 ? m.patches : size_t(grid.patches) * (m.n + 2) * (m.n + 2);
    std::vector<double> diagonal(count, 0.0);
    for (size_t i = 0; i < count; ++i) {
        if (m.n > 0) {
            if (grid.coef[first + i].w > 0) diagonal[i] = 1.0 / grid.coef[first + i].w;
        } else {
            const uint a = m.ghost_first;
            diagonal[i] = k.aggregateValue(a, k.loadAggregateWord(k.aggregateField(a, kAggregateDiagonal) + uint(i)));
        }
    }
    std::vector<float> x(grid.multigridUnknownCount(), 0.0f), y = x, zero = x;
    uint64_t seed = 0x9E3779B97F4A7C15ull;
    for (size_t i = first; i < first + count; ++i) x[i] = centredNoise(seed);
    auto deflate = [&](std::vector<float>& v) {
        double sum = 0, weight = 0;
        for (size_t i = 0; i < count; ++i) sum += double(v[first + i]) * diagonal[i], weight += diagonal[i];
        const float mean = weight > 0 ? float(sum / weight) : 0.0f;
        double norm = 0;
        for (size_t i = first; i < first + count; ++i) v[i] -= mean, norm += double(v[i]) * v[i];
        return std::sqrt(norm);
    };
    double norm = deflate(x), rho = 0;
    for (int iteration = 0; iteration < 300 && norm > 0; ++iteration) {
        k.bind(grid, nullptr, nullptr, x.data(), zero.data());
        levelPass(k, kMultigridSmooth, m, y.data());
        const double next = deflate(y);
        rho = std::max(rho, next / norm);
        for (size_t i = first; i < first + count; ++i) x[i] = y[i] / float(next > 0 ? next : 1);
        norm = next > 0 ? 1.0 : 0.0;
    }
    grid.coarse_rho = std::clamp(rho, 0.05, 0.9999);
    const int sweeps = chebyshevSweeps(grid.coarse_rho, tolerance, kMostCoarseSweeps);
    grid.coarse_sweeps = uint32_t(std::max(sweeps, 3)) | 1u; // odd: the result lands where the V-cycle reads it
}

namespace {

// The largest |eigenvalue| of the symmetric tridiagonal matrix with `diagonal` and
// `off` (off[j] between j and j + 1): bisection on Sturm sequence counts.
double tridiagonalRadius(const std::vector<double>& diagonal, const std::vector<double>& off) {
    const size_t m = diagonal.size();
    double bound = 0; // Gershgorin
    for (size_t j = 0; j < m; ++j)
        bound = std::max(bound, std::abs(diagonal[j]) + (j > 0 ? std::abs(off[j - 1]) : 0.0) +
                                    (j + 1 < m ? std::abs(off[j]) : 0.0));
    auto below = [&](double x) { // eigenvalues under x
        int count = 0;
        double q = 1;
        for (size_t j = 0; j < m; ++j) {
            q = diagonal[j] - x - (j > 0 ? off[j - 1] * off[j - 1] / q : 0.0);
            if (q == 0) q = 1e-300;
            count += q < 0;
        }
        return count;
    };
    auto extreme = [&](int rank) { // the eigenvalue of this rank from the bottom
        double lo = -bound, hi = bound;
        for (int k = 0; k < 100; ++k) {
            const double mid = 0.5 * (lo + hi);
            (below(mid) > rank ? hi : lo) = mid;
        }
        return 0.5 * (lo + hi);
    };
    return std::max(std::abs(extreme(0)), std::abs(extreme(int(m) - 1)));
}

} // namespace

double diffusionSweepRadius(const FluidGrid& grid, double kappa_dt, double ceiling) {
    // Lanczos on the sweep J x = (I + C D)^-1 C N x of the homogeneous problem (I + C A) x = 0,
    // N = D - A: J is self-adjoint in the inner product weighted by C^-1 + D (A is symmetric), so
    // the tridiagonal matrix's extreme eigenvalues approach J's from inside, and far faster than
    // a power iteration's ratio does near 1.
    const size_t cells = stateSize(grid);
    std::vector<double> weight(cells, 0.0);
    forEachInterior(grid, [&](int, int, int, int i) {
        if (grid.coef[size_t(i)].w <= 0) return; // a cell with no neighbours takes no part
        const double c = kappa_dt * double(grid.n) * grid.n / grid.cell_pos[size_t(i)].w, d = 1.0 / grid.coef[size_t(i)].w;
        for (uint32_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane)
            weight[size_t(i + statePlaneOffset(grid.n, grid.patches, plane))] = 1.0 / c + d;
    });
    auto inner = [&](const std::vector<vec4>& a, const std::vector<vec4>& b) {
        double sum = 0;
        for (size_t i = 0; i < cells; ++i) sum += weight[i] * double(dot(a[i], b[i]));
        return sum;
    };
    Kernels k;
    const vec4 kappa = vec4(float(kappa_dt)), zeros(0);
    std::vector<vec4> zero(cells, zeros);
    auto sweep = [&](std::vector<vec4>& x, std::vector<vec4>& out) {
        fillStateGhosts(k, grid, x);
        k.bind(grid, x.data(), zero.data(), nullptr, nullptr);
        for (uint32_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane) {
            const int offset = statePlaneOffset(grid.n, grid.patches, plane);
            forEachInterior(grid, [&](int, int, int, int i) { out[size_t(i + offset)] = k.diffuseJacobi(grid.n, kappa, i, offset); });
        }
    };
    // A smooth start (the largest eigenvalue is the smoothest mode's) with noise for the rest.
    std::vector<vec4> v(cells, zeros), previous(cells, zeros), w(cells, zeros);
    uint64_t seed = 0x2545F4914F6CDD1Dull;
    forEachInterior(grid, [&](int, int, int, int i) {
        for (int c = 0; c < 4; ++c) v[size_t(i)][c] = 1.0f + centredNoise(seed);
    });
    double norm = std::sqrt(inner(v, v));
    if (norm <= 0) return 0.0;
    for (vec4& e : v) e /= float(norm);
    std::vector<double> diagonal, off;
    double rho = 0;
    for (int j = 0; j < 200; ++j) {
        sweep(v, w);
        const double alpha = inner(w, v), beta = off.empty() ? 0.0 : off.back();
        for (size_t i = 0; i < cells; ++i) w[i] -= float(alpha) * v[i] + float(beta) * previous[i];
        diagonal.push_back(alpha);
        const double next = std::sqrt(inner(w, w));
        if (j % 5 == 4 || next <= 1e-12) {
            const double estimate = tridiagonalRadius(diagonal, off);
            // Settled once five more steps move it by under 1e-4 of 1 - rho, the part the
            // Chebyshev weights depend on.
            const bool settled = std::abs(estimate - rho) < 1e-4 * (1.0 - estimate);
            rho = estimate;
            if (settled || rho >= ceiling || next <= 1e-12) break;
        }
        off.push_back(next);
        std::swap(previous, v);
        for (size_t i = 0; i < cells; ++i) v[i] = w[i] / float(next);
    }
    return rho;
}

double diffusionSweepRadiusBound(const FluidGrid& grid, double kappa_dt) {
    // J = S^-1 N with S = C^-1 + D and N = D - A: A is positive semi-definite (the geometry's
    // corner limit keeps it so), so x.N x <= x.D x and J's Rayleigh quotient stays under
    // max c d / (1 + c d).
    double bound = 0;
    forEachInterior(grid, [&](int, int, int, int i) {
        if (grid.coef[size_t(i)].w <= 0) return; // a cell with no neighbours takes no part
        const double d = 1.0 / grid.coef[size_t(i)].w, c = kappa_dt * double(grid.n) * grid.n / grid.cell_pos[size_t(i)].w;
        bound = std::max(bound, c * d / (1.0 + c * d));
    });
    return bound;
}

std::pair<double, double> CpuFluidSolver::divergenceBeforeAfter() {
    return measureDivergence(grid_, params_, before_projection_, state_.pressure);
}

} // namespace bubble
