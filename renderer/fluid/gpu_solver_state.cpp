// The GPU solver's state I/O: uploading a state (and the control buffer's set-up for it),
// downloading it, and the measurements made on downloaded buffers.
#include "fluid/gpu_solver.h"

#include "fluid/cpu_solver.h"
#include "vk/context.h"

#include <stdexcept>

namespace bubble {

void GpuFluidSolver::setState(const FluidState& state) {
    if (state.cells.size() != stateSize(grid_)) throw std::invalid_argument("GpuFluidSolver::setState: wrong size");
    setCurrent(0);
    before_projection_ = -1;
    vk::upload(context_, resources_.state[current_], state.cells.data(), state.cells.size() * sizeof(glm::vec4));
    if (state.pressure.size() != grid_.cellCount()) throw std::invalid_argument("GpuFluidSolver::setState: wrong pressure size");
    if (state.pressure_previous.size() != state.pressure.size())
        throw std::invalid_argument("GpuFluidSolver::setState: wrong previous pressure size");
    vk::upload(context_, resources_.pressure, state.pressure.data(), state.pressure.size() * sizeof(float));
    vk::upload(context_, resources_.pressure_previous, state.pressure_previous.data(), state.pressure_previous.size() * sizeof(float));
    const size_t coarse_first = grid_.cellCount();
    if (!state.coarse_film_coefficients.empty()) {
        if (state.coarse_film_coefficients.size() != grid_.coarseLevelsCellCount())
            throw std::invalid_argument("GpuFluidSolver::setState: wrong film coefficient size");
        std::vector<glm::vec4> coefficients;
        for (const glm::vec2& c : state.coarse_film_coefficients) coefficients.emplace_back(c, 0.0f, 0.0f);
        vk::upload(context_, resources_.cell_coefficients, coefficients.data(), coefficients.size() * sizeof(glm::vec4),
                   coarse_first * sizeof(glm::vec4));
    }
    film_coarse_ = {!state.coarse_film_coefficients.empty(), false};
    FluidState resumed = state;
    resumeFilmTargets(resumed, grid_, params_);
    volume_targets_ = resumed.volume_targets;
    surfactant_targets_ = resumed.surfactant_targets;
    steps_ = state.steps;
    time_ = state.time;
    last_cycles_ = 1;
    planes_recorded_ = false; // the upload below clears them
    gpu::SolverControl control{};
    // A gated dispatch's arguments at args[k]: its y and z counts now, its x count kept in
    // groups[k / 3] for the GPU to open it with.
    auto gatedArgs = [](uint32_t* args, uint32_t* groups, uint32_t k, glm::uvec3 counts) {
        groups[k / 3] = counts.x;
        args[k + 1] = counts.y;
        args[k + 2] = counts.z;
    };
    control.levels = uint32_t(grid_.multigridLevelCount());
    for (uint32_t l = uint32_t(grid_.levels.size()); l < control.levels; ++l) { // an aggregate level: a dispatch over its rows
        const FluidGrid::AggregateLevel& level = grid_.aggregate_levels[l - grid_.levels.size()];
        gatedArgs(control.level_args, control.level_groups, gpu::levelArgsIndex(gpu::kLevelWhole, l), {groupsFor(level.rows), 1, 1});
        control.level_layout[l] = {0, level.base, l - uint32_t(grid_.levels.size()), level.rows};
    }
    for (uint32_t l = 0; l < grid_.levels.size(); ++l) {
        const GridLevel& level = grid_.levels[l];
        const glm::uvec3 parts[3] = {{tilesFor(level.n), tilesFor(gpu::multigridRows(level.n)), grid_.patches}, // kLevelWhole
                                     columnGroups(level.n, grid_.patches, context_.profile()),                  // kLevelInterior
                                     {groupsFor(size_t(grid_.patches) * (4 * level.n + 4)), 1, 1}};             // kLevelGhosts
        for (uint32_t part = 0; part < 3; ++part)
            gatedArgs(control.level_args, control.level_groups, gpu::levelArgsIndex(part, l), parts[part]);
        control.level_layout[l] = {level.n, level.base, level.ghost_first, 0};
    }
    control.single_args[1] = control.single_args[2] = 1;
    for (uint32_t l = 1; l < control.levels; ++l)
        for (uint32_t pass = 0; pass < 2; ++pass)
            gatedArgs(control.film_args, control.film_groups, gpu::filmArgsIndex(pass, l), filmGroups(pass, l));
    for (uint32_t shape = 0; shape < BUBBLE_END_DISPATCHES; ++shape)
        gatedArgs(control.end_args, control.end_groups, 3 * shape, endGroups(shape));
    control.max_iterations = uint32_t(params_.max_pressure_cycles);
    control.tolerance = float(params_.residual);
    control.film_area = float(grid_.area);
    setFilmControl(control);
    vk::upload(context_, resources_.control, &control, sizeof control);
    runPass(FluidPass::Ghosts, {}); // what is drawn before the first step has no seams
}

void GpuFluidSolver::setFilmControl(gpu::SolverControl& control) const {
    const std::vector<FilmPhysics> films = filmPhysics(params_, grid_.patches);
    if (films.size() > BUBBLE_MAX_FILMS)
        throw std::invalid_argument("GpuFluidSolver: " + std::to_string(films.size()) + " films, at most " +
                                    std::to_string(BUBBLE_MAX_FILMS));
    control.film_count = uint32_t(films.size());
    for (size_t f = 0; f < films.size(); ++f) {
        gpu::FilmTotals& t = control.films[f];
        t.first_patch = films[f].first_patch;
        t.volume_target = float(volume_targets_[f]);
        t.surfactant_target = float(surfactant_targets_[f]);
        t.evaporation = float(films[f].evaporation);
        t.scale = t.surfactant_scale = 1.0f;
    }
}

void GpuFluidSolver::readFilmTargets(const gpu::SolverControl& control) {
    for (size_t f = 0; f < volume_targets_.size(); ++f) volume_targets_[f] = control.films[f].volume_target;
}

FluidState GpuFluidSolver::state() {
    FluidState s;
    s.cells = vk::downloadVector<glm::vec4>(context_, resources_.state[current_]);
    s.pressure = levelZeroPressure();
    s.pressure_previous = vk::downloadVector<float>(context_, resources_.pressure_previous);
    if (film_coarse_.coefficients_held) {
        const size_t coarse_first = grid_.cellCount();
        std::vector<glm::vec4> coefficients(grid_.coarseLevelsCellCount());
        vk::download(context_, resources_.cell_coefficients, coefficients.data(), coefficients.size() * sizeof(glm::vec4),
                     coarse_first * sizeof(glm::vec4));
        for (const glm::vec4& c : coefficients) s.coarse_film_coefficients.emplace_back(c.x, c.y);
    }
    // Steps recorded by recordStep (all done now) leave the host's copy of the target behind.
    if (anyEvaporation(params_)) readFilmTargets(resources_.hostControl());
    s.volume_targets = volume_targets_;
    s.surfactant_targets = surfactant_targets_;
    s.steps = steps_;
    s.time = time_;
    return s;
}

void GpuFluidSolver::setParams(const FluidParams& params) {
    const bool back_to_stam = params.model == FilmModel::Stam && params_.model != FilmModel::Stam;
    params_ = params;
    // The films' evaporation rates are the control buffer's (the viewer's slider changes them).
    const std::vector<FilmPhysics> films = filmPhysics(params_, grid_.patches);
    for (size_t f = 0; f < films.size() && f < BUBBLE_MAX_FILMS; ++f) {
        const float rate = float(films[f].evaporation);
        vk::upload(context_, resources_.control, &rate, sizeof rate,
                   offsetof(gpu::SolverControl, films) + f * sizeof(gpu::FilmTotals) + offsetof(gpu::FilmTotals, evaporation));
    }
    if (back_to_stam) {
        vk::upload(context_, resources_.operator_stencils, grid_.laplacian_operator.data(),
                   grid_.laplacian_operator.size() * sizeof(glm::vec4));
        if (!grid_.aggregates.empty())
            vk::upload(context_, resources_.aggregates, grid_.aggregates.data(), grid_.aggregates.size() * sizeof(uint32_t));
        film_coarse_.built = false; // the film's coefficients stay, for its coarser levels once it is back
    }
}

std::pair<double, double> GpuFluidSolver::divergenceBeforeAfter() {
    if (before_projection_ < 0) return {0.0, 0.0};
    // The same kernels on the CPU, over the GPU's buffers.
    return measureDivergence(grid_, params_, vk::downloadVector<glm::vec4>(context_, resources_.state[before_projection_]),
                             levelZeroPressure());
}

std::vector<float> GpuFluidSolver::levelZeroPressure() {
    std::vector<float> pressure(grid_.cellCount());
    vk::download(context_, resources_.pressure, pressure.data(), pressure.size() * sizeof(float));
    return pressure;
}

} // namespace bubble
