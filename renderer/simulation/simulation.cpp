#include "simulation/simulation.h"

#include "base/file_names.h"
#include "burst/cpu_burst.h"
#include "burst/gpu_burst.h"
#include "film/film_lut.h"
#include "fluid/cpu_solver.h"
#include "fluid/gpu_solver.h"
#include "fluid/moving_surface.h"
#include "fluid/state_fields.h"
#include "fluid/step_plan.h"
#include "render/camera.h"
#include "scene/mesh_rig.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace bubble {

namespace {

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

} // namespace

Simulation::Simulation(SimulationSettings settings) : Simulation(std::move(settings), nullptr) {}

Simulation::Simulation(SimulationSettings settings, std::shared_ptr<vk::Context> context)
    : settings_(std::move(settings)), scene_file_(loadScene(settings_)), params_(resolveFluidParams(settings_, scene_file_.settings)),
      burst_params_(settings_.burst ? resolveBurstParams(settings_, scene_file_.settings) : BurstParams{}),
      animation_(chooseAnimation(scene_file_.soup.rig.get(), settings_.animation, settings_.scene)), surface_(posedSurface()),
      grid_(checkedGrid()) {
    params_.films = sceneFilmOverrides(scene_file_.settings, surface_, settings_.scene);
    start_geometry_ = bubble::checkpointInfo(grid_, params_);
    if (resolveShapeDynamics(settings_, scene_file_.settings)) {
        // What turned it on: the client's setting, or the scene's key.
        const std::string shape_dynamics = settings_.shape_dynamics ? settings_.name("shape_dynamics")
                                                                    : settings_.scene + ": extras.bubble.shape_dynamics";
        if (animation_)
            throw InputError(shape_dynamics + ": the scene's animation moves its meshes already: give " + settings_.name("animation") +
                             " none for a shape that moves by itself");
        // The shape moves by itself, from a squash or a poke if asked: the film starts on its first shape.
        shapes_ = std::make_unique<FilmShapes>(surface_, grid_, params_, settings_.scene);
        for (size_t f = 0; f < shapes_->count(); ++f)
            if (shapes_->degree(f) < 2)
                settings_.warning(shape_dynamics + ": " + filmLabel(surface_, f) + "'s cage has too few control points to hold any " +
                                  "deformation (a squash needs at least 9; subdivide its mesh once): its shape moves only as a whole");
        if (auto it = settings_.values.find("squash"); it != settings_.values.end()) shapes_->squash(it->second);
        if (settings_.poke_at) shapes_->poke(*settings_.poke_at, settings_.poke_speed);
        surface_.limit.setCagePositions(shapes_->cage(surface_.limit.cagePositions()));
        rebuildFluidGeometry(grid_, surface_);
        shape_start_ = shapes_->state();
    }
    grid_.moving = surfaceMoves();
    start_ = initialFluidState(grid_, params_);
    if (settings_.cpu) {
        if (context) throw std::invalid_argument("Simulation: the CPU reference runs on no device");
        solver_ = std::make_unique<CpuFluidSolver>(grid_, params_);
    } else {
        context_ = context ? std::move(context) : std::make_shared<vk::Context>(settings_.device);
        auto gpu = std::make_unique<GpuFluidSolver>(*context_, grid_, params_);
        gpu_ = gpu.get();
        solver_ = std::move(gpu);
    }
    host_film_ = start_.cells;
    if (settings_.burst) {
        if (gpu_) {
            auto engine = std::make_unique<GpuBurstEngine>(*context_, grid_);
            gpu_burst_ = engine.get();
            burst_engine_ = std::move(engine);
        } else {
            burst_engine_ = std::make_unique<CpuBurstEngine>(grid_, host_film_);
        }
        makeBurst();
    }
    restart(start_);
}

Simulation::~Simulation() = default;

std::vector<FilmOverrides> sceneFilmOverrides(const SceneSettings& scene, const SubdivisionSurface& surface, const std::string& name) {
    const std::vector<SoupFilm>& films = surface.films;
    if (films.size() > BUBBLE_MAX_FILMS)
        throw InputError(name + ": " + std::to_string(films.size()) + " films (mesh nodes), at most " + std::to_string(BUBBLE_MAX_FILMS) +
                         " in one scene: mark the others' extras.bubble \"prop\": true");
    const std::vector<uint32_t> first = surface.filmFirstPatches();
    std::vector<FilmOverrides> out;
    for (size_t f = 0; f < films.size(); ++f) {
        FilmOverrides o;
        for (const SceneFilm& film : scene.films)
            if (film.node == films[f].node) o = film.overrides;
        o.first_patch = first[f];
        out.push_back(o);
    }
    return out;
}

FluidGrid Simulation::checkedGrid() const {
    const uint64_t patches = uint64_t(surface_.limit.patchCount());
    const uint64_t tessellated = settings_.tessellation ? patches * (settings_.tessellation + 1) * (settings_.tessellation + 1) : 0;
    MemoryEstimate{settings_.image_pixels ? settings_.image_pixels(uint32_t(patches), params_.resolution) : 0,
                   patches * (params_.resolution + 2) * (params_.resolution + 2), tessellated}
        .check(settings_.max_memory_bytes, settings_.name);
    return buildFluidGrid(surface_, params_.resolution);
}

void Simulation::restart(const FluidState& state) {
    start_ = state;
    solver_->setState(state);
    host_film_ = state.cells;
    first_ = filmFigures(grid_, params_, state.cells);
    first_films_.clear();
    for (const FilmPhysics& film : filmRanges())
        first_films_.push_back(filmFigures(grid_, params_, state.cells, INFINITY, nullptr, {film.first_patch, film.patch_end}));
    guard_ = std::make_unique<FlowGuard>(grid_, params_, first_);
    steps_ = 0;
    flow_steps_ = 0;
    iterations_ = 0;
    capped_steps_ = 0;
    step_ms_.clear();
}

StepReport Simulation::flowStep(const StepInput& input) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepReport report = solver_->step(input); // the GPU's submits the pressure solve's V-cycles while they are needed
    const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    step_ms_.push_back(gpu_ ? gpu_->lastStepMilliseconds() : wall_ms);
    iterations_ += report.pressure_cycles;
    if (report.pressure_cycles >= params_.max_pressure_cycles && report.residual > params_.residual) ++capped_steps_;
    ++flow_steps_;
    if (burst_) {
        handFilmToBurst();
        burst_->afterFlowStep(flowClock(), filmCells());
    }
    guard_->afterStep(*solver_, report, totalSteps(), bursting()); // a diverged film "ruptures"
    moveSurfaceOn(1);
    return report;
}

void Simulation::handFilmToBurst() {
    if (gpu_burst_) gpu_burst_->setFilm(gpu_->currentState());
    else host_film_ = solver_->state().cells;
}

void Simulation::advanceBurst(double seconds) {
    if (burst_) burst_->advance(seconds);
}

SubdivisionSurface Simulation::posedSurface() const {
    SubdivisionSurface surface = buildSubdivisionSurface(scene_file_.soup, settings_.scene);
    if (animation_) surface.limit.setCagePositions(surface.cageFromSoup(surface.rig->positionsAt(animation_, 0.0)));
    return surface;
}

std::vector<glm::dvec3> Simulation::cageAt(double seconds) const { return surface_.cageFromSoup(surface_.rig->positionsAt(animation_, seconds)); }

void Simulation::moveSurface(const std::vector<glm::dvec3>& cage) {
    surface_.limit.setCagePositions(cage);
    rebuildFluidGeometry(grid_, surface_);
    solver_->geometryChanged();
    if (burst_engine_) burst_engine_->geometryChanged();
    renderer_surface_stale_ = export_mesh_stale_ = true; // tessellated from the old shape: made again when next drawn
}

void Simulation::reshape(const std::vector<glm::dvec3>& cage) { reshape(cage, solver_->state()); }

void Simulation::reshape(const std::vector<glm::dvec3>& cage, FluidState state) {
    const auto t0 = std::chrono::steady_clock::now();
    const CellFrames before = cellFrames(grid_);
    moveSurface(cage);
    carryFilm(grid_, before, state.cells);
    state.coarse_film_coefficients.clear(); // restricted from the old geometry's operator
    solver_->setState(state);               // its ghosts filled
    handFilmToBurst();
    reshape_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
}

StepReport Simulation::step(long n) {
    StepReport report;
    for (long s = 0; s < n; ++s, ++steps_) {
        if (bursting()) {
            report = {};
            advanceBurst(params_.dt); // the flow stands still while the film bursts
        } else {
            report = flowStep();
        }
    }
    return report;
}

bool Simulation::bursting() const { return burst_ && burst_->started() && !flowResumed(); }
bool Simulation::flowResumed() const {
    return burst_ && surface_.films.size() > 1 && burst_->frontStopped() && !burst_->gone();
}
std::optional<double> Simulation::burstStart() const {
    return burst_ && burst_->started() ? std::optional<double>(burst_->clock().startTime()) : std::nullopt;
}

bool Simulation::gone() const { return burst_ && burst_->gone(); }

double Simulation::time() const {
    return timeAfterFlow(flowClock()); // the solver's clock, without reading its state back
}

double Simulation::timeAfterFlow(double flow_time) const {
    if (!burst_ || !burst_->started()) return flow_time;
    // Flowing on after the burst: the flow's time since, after the burst's milliseconds.
    return flowResumed() ? flow_time + burst_->clock().clock() : burst_->time(flow_time);
}

nlohmann::json Simulation::runRecord() const {
    return bubble::runRecord(settings_.scene, params_, grid_.extent * params_.metres_per_unit);
}

FluidState Simulation::state() const { return solver_->state(); }

std::vector<glm::vec4> Simulation::burstRecord() const {
    return burst_engine_ ? burst_engine_->record() : std::vector<glm::vec4>(grid_.cellCount(), glm::vec4(0.0f));
}

std::vector<float> Simulation::thicknessNm() const {
    const FluidState s = state();
    std::vector<float> out;
    out.reserve(grid_.interiorCount());
    forEachInterior(grid_, [&](int, int, int, int index) { out.push_back(s.cells[size_t(index)].z); });
    return out;
}

std::vector<float> Simulation::surfactant() const {
    const FluidState s = state();
    const StateSlot g = stateSlot(stateField("surfactant"));
    std::vector<float> out;
    out.reserve(grid_.interiorCount());
    forEachInterior(grid_, [&](int, int, int, int index) { out.push_back(s.cells[g.plane * grid_.cellCount() + size_t(index)][int(g.lane)]); });
    return out;
}

std::vector<glm::dvec3> Simulation::velocityWorld() const {
    const FluidState s = state();
    std::vector<glm::dvec3> out;
    out.reserve(grid_.interiorCount());
    forEachInterior(grid_, [&](int, int, int, int index) { out.push_back(worldVelocity(grid_, params_, uint32_t(index), s.cells[size_t(index)])); });
    return out;
}

std::vector<glm::dvec3> Simulation::cellPositions() const {
    std::vector<glm::dvec3> out;
    out.reserve(grid_.interiorCount());
    const double m = params_.metres_per_unit;
    forEachInterior(grid_, [&](int, int, int, int index) { out.push_back(glm::dvec3(glm::vec3(grid_.cell_pos[size_t(index)])) * m); });
    return out;
}

std::string Simulation::cellTable() const {
    const FluidState s = state();
    const std::vector<glm::vec4> record = burstRecord();
    const double burst_start = burst_ ? burst_->clock().startTime() : 0.0;
    std::string csv = "patch,i,j,x,y,z,area_m2,thickness_nm,surfactant,ux,uy,uz,arrival_time_s\n";
    const double m = params_.metres_per_unit, inv_cells = 1.0 / (double(grid_.n) * grid_.n);
    const StateSlot g = stateSlot(stateField("surfactant"));
    char row[384];
    forEachInterior(grid_, [&](int p, int x, int y, int index) {
        const size_t i = size_t(index);
        const glm::vec4 c = s.cells[i], at = grid_.cell_pos[i];
        const glm::dvec3 u = worldVelocity(grid_, params_, uint32_t(i), c);
        std::snprintf(row, sizeof row, "%d,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,", p, x, y, at.x * m, at.y * m, at.z * m,
                      at.w * inv_cells * m * m, c.z, s.cells[g.plane * grid_.cellCount() + i][int(g.lane)], u.x, u.y, u.z);
        csv += row;
        if (record[i].w != 0.0f) {
            std::snprintf(row, sizeof row, "%.9g", burst_start + record[i].x);
            csv += row;
        }
        csv += "\n";
    });
    return csv;
}

Simulation::Figures Simulation::figures(double above_nm) const {
    const FluidState s = state();
    const std::vector<glm::vec4> record = burstRecord();
    Figures f;
    f.film = filmFigures(grid_, params_, s.cells, above_nm, &record);
    guard_->check(f.film, s.steps); // before any figure is reported or written
    f.pattern = filmPattern(grid_, params_, s.cells, &record);
    if (burst_) f.burst = burstFigures(grid_, params_, burst_->clock(), record, s.cells);
    for (const FilmPhysics& film : filmRanges()) {
        const PatchRange range{film.first_patch, film.patch_end};
        f.films.push_back(filmFigures(grid_, params_, s.cells, above_nm, &record, range));
        f.film_bursts.push_back(burst_ ? burstFigures(grid_, params_, burst_->clock(), record, s.cells, range) : BurstFigures{});
    }
    f.time_s = timeAfterFlow(s.time);
    const double m = params_.metres_per_unit;
    f.area_m2 = grid_.area * m * m;
    f.extent_m = (grid_.box_high - grid_.box_low) * m;
    f.surface_tension_n_per_m = kWaterSurfaceTension - kGasConstant * params_.temperature * f.film.surfactant_mol / f.area_m2;
    return f;
}

void Simulation::checkFlow() const {
    const FluidState s = state();
    guard_->check(filmFigures(grid_, params_, s.cells), totalSteps());
}

nlohmann::json Simulation::stats() const {
    const double table_max_nm = FilmLutParams{}.max_thickness_nm;
    const Figures last = figures(table_max_nm);
    const FluidState end = state();
    const auto [div_before, div_after] = flow_steps_ > 0 ? solver_->divergenceBeforeAfter() : std::pair{0.0, 0.0};
    nlohmann::json stats = runRecord();
    const bool burst_started = burstStart().has_value();
    stats.update({
        {"solver", gpu_ ? "gpu" : "cpu"},
        {"device", context_ ? std::string(context_->properties().deviceName) : std::string("cpu reference")},
        {"steps", steps_},
        {"steps_total", end.steps},
        {"time_s", last.time_s},
        {"dt_s", params_.dt},
        {"resolution", grid_.n},
        {"patches", grid_.patches},
        {"metres_per_unit", params_.metres_per_unit},
        {"surface_area_m2", last.area_m2},
        {"surface_tension_n_per_m", last.surface_tension_n_per_m},
        {"animation", animation_ ? nlohmann::json(surface_.rig->animations()[*animation_].name) : nlohmann::json()},
        // SI: m^3 of liquid, mol of surfactant on one face.
        {"volume_start", first_.volume_m3},
        {"volume_end", last.film.volume_m3},
        {"surfactant_start", first_.surfactant_mol},
        {"surfactant_end", last.film.surfactant_mol},
        {"kinetic_energy", last.film.kinetic_energy_j},
        {"thickness_min_nm", last.film.thickness_min_nm},
        {"thickness_mean_nm", last.film.thickness_mean_nm},
        {"thickness_max_nm", last.film.thickness_max_nm},
        {"thickness_below_rupture_fraction", last.film.below_rupture_fraction},
        {"thickness_above_table_fraction", last.film.above_nm_fraction},
        {"thickness_gradient_nm_per_mm", last.pattern.thickness_gradient_nm_per_mm},
        {"enstrophy", last.pattern.enstrophy_m2_per_s2}, // m^2/s^2: the vorticity squared over the film's area
        {"rupture_nm", params_.rupture_nm},
        // The burst: when it began (null: it did not), the surface its front has swept, when
        // the film was gone (null: not yet), and the liquid its rim holds.
        {"burst_start_s", burst_started ? nlohmann::json(*burstStart()) : nlohmann::json()},
        {"burst_area_fraction", last.burst.area_fraction},
        {"burst_time_s", last.burst.gone_time_s ? nlohmann::json(*last.burst.gone_time_s) : nlohmann::json()},
        {"burst_film_volume", last.burst.film_volume_m3},
        {"burst_rim_volume", last.burst.rim_volume_m3},
        {"burst_sub_step_s", burst_ ? burst_->clock().subStep() : 0.0},
        {"divergence_max", div_before > 0 ? div_after / div_before : 0.0},
        {"divergence_before_projection", div_before},
        {"divergence_after_projection", div_after},
        {"pressure_cycles_mean", flow_steps_ > 0 ? iterations_ / double(flow_steps_) : 0.0},
        {"pressure_cap_steps", capped_steps_},
        {"multigrid_levels", grid_.levels.size()},
        {"coarse_sweeps", grid_.coarse_sweeps},
        {"diffusion_sweeps", diffusionWeights(grid_, params_).size()},
        {"diffusion_radius", diffusionRadius(grid_, params_)},
        {"nonfinite", last.film.nonfinite},
        {"ms_per_step_median", median(step_ms_)},
        {"reshape_ms_median", median(reshape_ms_)}, // the surface moved and the film carried onto it, per step (0: still)
        {"gpu_memory_bytes", gpu_ ? gpu_->gpuBytes() : size_t(0)},
    });
    // Each film (mesh node) apart, in node order.
    nlohmann::json films = nlohmann::json::array();
    for (size_t k = 0; k < last.films.size(); ++k) {
        const FilmFigures& film = last.films[k];
        const BurstFigures& burst = last.film_bursts[k];
        films.push_back({
            {"node", surface_.films[k].node},
            {"name", surface_.films[k].name},
            {"volume_start", first_films_[k].volume_m3},
            {"volume_end", film.volume_m3},
            {"surfactant_start", first_films_[k].surfactant_mol},
            {"surfactant_end", film.surfactant_mol},
            {"burst_area_fraction", burst.area_fraction},
            {"burst_time_s", burst.gone_time_s ? nlohmann::json(*burst.gone_time_s) : nlohmann::json()},
            {"thickness_min_nm", film.thickness_min_nm},
            {"thickness_mean_nm", film.thickness_mean_nm},
            {"thickness_max_nm", film.thickness_max_nm},
        });
    }
    stats["films"] = films;
    stats["shape_dynamics"] = shapes_ != nullptr;
    if (shapes_) stats.update(shapes_->figures(grid_));
    return stats;
}

CheckpointInfo Simulation::checkpointInfo() const {
    CheckpointInfo info = bubble::checkpointInfo(grid_, params_);
    info.geometry_fingerprint = start_geometry_.geometry_fingerprint; // the shape at the start: an animation moves it
    info.film_area = start_geometry_.film_area;
    if (animation_) info.animation = animationFingerprint(*animation_, surface_.rig->animations()[*animation_].name);
    if (shapes_) { // as the shape it moves from had it (the air friction's default follows its size)
        info.physics = start_geometry_.physics;
        info.shape_count = shapes_->state().size();
    }
    return info;
}

void Simulation::saveState(const std::string& path, const CheckpointInfo& info) const {
    FluidState s = state();
    if (shapes_) s.shape = shapes_->state();
    saveFluidState(path, s, info);
}

void Simulation::loadState(const std::string& path, const CheckpointInfo& info) {
    const FluidState loaded = loadFluidState(path, info);
    if (shapes_) { // the shape the checkpoint had, the flow's geometry on it (the state is set after)
        shapes_->setState(loaded.shape);
        moveSurface(shapes_->cage(surface_.limit.cagePositions()));
    }
    if (burst_) burst_->reset();
    if (animation_) moveSurface(cageAt(double(loaded.steps) * params_.dt)); // the checkpoint's film lies on that pose
    restart(loaded);
}

BubbleRenderer& Simulation::renderer(const RenderSettings& settings, const std::string& environment) {
    if (!context_) throw std::runtime_error("rendering needs the GPU: this simulation runs the CPU reference");
    if (!renderer_) {
        renderer_ = std::make_unique<BubbleRenderer>(*context_, surface_.limit, sceneFilmLuts(scene_file_.settings), renderer_format_,
                                                     settings, environment);
        renderer_->setFilms(surface_.filmFirstPatches());
        if (gpu_burst_)
            burst_drawn_ = std::make_unique<vk::Buffer>(*context_, GpuBurstEngine::drawBytes(grid_), GpuBurstEngine::kDrawUsage,
                                                        vk::MemoryUse::GpuOnly);
    } else if (renderer_surface_stale_) {
        renderer_->updateSurface(surface_.limit);
    }
    renderer_surface_stale_ = false;
    return *renderer_;
}

void Simulation::draw(const OrbitCamera& camera, const vk::OffscreenTarget& target, bool droplets, bool for_readback) {
    renderer();
    const bool burst = burstStart().has_value(); // its record keeps what it swept gone, after it too
    const vk::Buffer& drawn = burst ? *burst_drawn_ : gpu_->currentState();
    const VkExtent2D extent{target.width(), target.height()};
    context_->submitOnce([&](VkCommandBuffer cmd) {
        if (burst) recordDrawn(cmd, *burst_drawn_);
        recordDraw(cmd, drawn, camera, target.color().get(), target.color().view(), extent, droplets);
        if (for_readback)
            vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    });
}

std::vector<glm::vec3> Simulation::framed(std::vector<glm::vec3> points) const {
    auto sphere = [](const std::vector<glm::vec3>& p) {
        glm::vec3 centre;
        float radius;
        boundingSphere(p, centre, radius);
        return std::pair{centre, radius};
    };
    if (animation_ && !points.empty()) {
        // Every pose the animation takes, its cage drawn in about its centre as far as the
        // surface now lies inside the cage now (a cage encloses its limit surface, loosely).
        auto floats = [](const std::vector<glm::dvec3>& cage) { return std::vector<glm::vec3>(cage.begin(), cage.end()); };
        const float inside = sphere(points).second / std::max(sphere(floats(surface_.limit.cagePositions())).second, 1e-6f);
        const double duration = surface_.rig->animations()[*animation_].duration;
        for (int k = 0; k <= 16; ++k) {
            const std::vector<glm::vec3> pose = floats(cageAt(duration * k / 16.0));
            const glm::vec3 centre = sphere(pose).first;
            for (const glm::vec3& p : pose) points.push_back(centre + inside * (p - centre));
        }
    } else if (auto squash = settings_.values.find("squash"); shapes_ && squash != settings_.values.end() && !points.empty()) {
        // A squash by F rings out to about 2 - F the other way: room for it about the centre.
        const glm::vec3 centre = sphere(points).first;
        const float room = 1.0f + float(std::abs(1.0 - squash->second));
        for (size_t i = 0, n = points.size(); i < n; ++i) points.push_back(centre + room * (points[i] - centre));
    }
    return points;
}

OrbitCamera Simulation::camera(float aspect) {
    OrbitCamera camera = sceneCamera(scene_file_.settings, framed(renderer().vertices()));
    if (!scene_file_.settings.camera && aspect < 1.0f) camera.fov_y /= aspect; // portrait: keep the bubble in frame
    return camera;
}

std::vector<float> Simulation::render(int width, int height, bool transparent) {
    if (!(width > 0 && height > 0 && width <= 16384 && height <= 16384))
        throw InputError("render: " + std::to_string(width) + "x" + std::to_string(height) + " is not an image size from 1x1 to 16384x16384");
    RenderSettings defaults;
    applySceneLighting(scene_file_.settings, defaults);
    renderer(defaults);
    if (!target_ || target_->width() != uint32_t(width) || target_->height() != uint32_t(height))
        target_ = std::make_unique<vk::OffscreenTarget>(*context_, uint32_t(width), uint32_t(height), kDisplayFormat);
    RenderSettings& settings = renderer_->settings();
    const bool before = settings.transparent_background;
    settings.transparent_background = transparent;
    draw(camera(float(width) / float(height)), *target_);
    settings.transparent_background = before;
    std::vector<float> rgba = target_->readbackRgba(*context_);
    replaceNonFinite(rgba);
    return rgba;
}

void Simulation::render(const std::string& path, int width, int height, bool transparent) {
    if (lowerExtension(path) != ".png") throw InputError(path + ": render writes PNG images (.png); HDR frames are `bubble render`'s");
    ImageWriteOptions options;
    options.metadata = frameMetadata(runRecord(), int(totalSteps()), time());
    writeImage(path, width, height, render(width, height, transparent), options);
}

const FilmMesh& Simulation::exportMesh(uint32_t tessellation) {
    if (!context_) throw std::runtime_error("exporting needs the GPU: this simulation runs the CPU reference");
    if (!export_mesh_) {
        export_mesh_ = std::make_unique<FilmMesh>();
        export_tessellation_ = tessellation;
        export_mesh_stale_ = true;
    }
    if (export_mesh_stale_) // made again in place from the moved surface: callers may hold it
        *export_mesh_ = tessellateFilm(*context_, surface_.limit, export_tessellation_, atlasLayout(grid_.patches, params_.resolution));
    export_mesh_stale_ = false;
    return *export_mesh_;
}

FilmExportView Simulation::exportView() {
    FilmExportView view;
    const OrbitCamera camera = sceneCamera(scene_file_.settings, framed(exportMesh().positions));
    view.camera_position = camera.position();
    view.camera_forward = glm::normalize(camera.target - camera.position());
    view.yfov = camera.fov_y;
    RenderSettings lighting;
    applySceneLighting(scene_file_.settings, lighting);
    view.sun_direction = lighting.sun_direction; // the scene's sun, or the renderer's default one
    view.sun_intensity = 3.0f * lighting.sun_radiance; // lux, as viewers expose a directional light
    return view;
}

std::string Simulation::exportGlb(const FluidState& state, uint32_t tessellation, int texture_bits, ThicknessAtlas* atlas, FilmTexture* texture) {
    if (texture_bits != 8 && texture_bits != 16) throw InputError("texture_bits: " + std::to_string(texture_bits) + " is not 8 or 16");
    ThicknessAtlas own_atlas;
    FilmTexture own_texture;
    const FilmMesh& mesh = exportMesh(tessellation);
    return filmFrameGlb(mesh, grid_, state, scene_file_.settings.film_ior, exportView(), texture_bits, atlas ? *atlas : own_atlas,
                        texture ? *texture : own_texture);
}

BubbleRenderer& Simulation::renderer(VkFormat format, const RenderSettings& settings, const std::string& environment) {
    if (!renderer_) renderer_format_ = format;
    return renderer(settings, environment);
}

void Simulation::makeBurst() {
    burst_ = std::make_unique<FilmBurst>(grid_, params_, burst_params_, *burst_engine_);
}

void Simulation::setPhysics(const FluidParams& params, const BurstParams& burst) {
    const double now = flowClock();
    std::vector<FilmOverrides> films = std::move(params_.films);
    params_ = params;
    params_.resolution = grid_.n;
    params_.films = std::move(films); // the scene's
    burst_params_ = burst;
    start_.time = now - double(flow_steps_) * params_.dt; // the flow's clock runs on from now
    if (gpu_) {
        gpu_->setParams(params_);
    } else {
        const FluidState state = solver_->state(); // the reference takes its parameters once made
        solver_ = std::make_unique<CpuFluidSolver>(grid_, params_);
        solver_->setState(state);
    }
    if (burst_ && !burst_->started()) makeBurst();
}

void Simulation::reset() {
    if (shapes_) { // the shape as it started (squashed or poked as asked)
        shapes_->setState(shape_start_, false);
        moveSurface(shapes_->cage(surface_.limit.cagePositions()));
    } else if (animation_) {
        moveSurface(cageAt(0.0));
    }
    if (burst_) {
        burst_->reset();
        makeBurst(); // a burst of the physics now
    }
    restart(initialFluidState(grid_, params_));
}

std::string Simulation::flowProblem() const {
    return flowBoundsProblem(filmFigures(grid_, params_, state().cells), guard_->bounds());
}

std::optional<Simulation::FilmHit> Simulation::filmAt(glm::vec3 origin, glm::vec3 direction) {
    if (!renderer_) throw std::logic_error("Simulation::filmAt: no renderer yet (its tessellation is what is hit)");
    // Moller-Trumbore against each triangle; the nearest hit.
    const BubbleRenderer& r = renderer(); // on the surface as it is now
    const std::vector<glm::vec3>& v = r.vertices();
    const std::vector<uint32_t>& idx = r.indices();
    float best = -1;
    uint32_t vertex = 0;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) {
        const glm::vec3 a = v[idx[t]], e1 = v[idx[t + 1]] - a, e2 = v[idx[t + 2]] - a;
        const glm::vec3 p = glm::cross(direction, e2);
        const float det = glm::dot(e1, p);
        if (std::abs(det) < 1e-12f) continue;
        const glm::vec3 s = origin - a;
        const float u = glm::dot(s, p) / det;
        if (u < 0 || u > 1) continue;
        const glm::vec3 q = glm::cross(s, e1);
        const float w = glm::dot(direction, q) / det;
        if (w < 0 || u + w > 1) continue;
        const float dist = glm::dot(e2, q) / det;
        if (dist > 0 && (best < 0 || dist < best)) {
            best = dist;
            vertex = idx[t];
        }
    }
    if (best < 0) return std::nullopt;
    // The film of the patch hit: the tessellation's vertices are patch-major.
    const std::vector<uint32_t> film_of_patch = filmOfPatch(params_, grid_.patches);
    const uint32_t side = renderer_->tessellation() + 1;
    const int film = int(film_of_patch[std::min<size_t>(vertex / (side * side), film_of_patch.size() - 1)]);
    return FilmHit{origin + best * direction, film};
}

void Simulation::burstAt(glm::dvec3 world) {
    if (!burst_) throw std::logic_error("Simulation::burstAt: this simulation runs without the burst (SimulationSettings::burst)");
    handFilmToBurst(); // the seed pass reads the film as it is now
    burst_->poke(world, flowClock(), filmCells());
}

void Simulation::moveSurfaceOn(int steps) {
    if (steps <= 0) return;
    if (shapes_) {
        FluidState state = solver_->state(); // the film that pulls the shape, as it is now
        for (int k = 0; k < steps; ++k) shapes_->step(params_.dt, grid_, params_, state);
        reshape(shapes_->cage(surface_.limit.cagePositions()), std::move(state));
    } else if (animation_) {
        reshape(cageAt(poseTime()));
    }
}

void Simulation::pokeShape(glm::dvec3 world, double speed) {
    if (!shapes_) throw InputError("a poke moves a shape with dynamics of its own: " + settings_.name("shape_dynamics") + " is off");
    shapes_->poke(world, speed);
}

void Simulation::recordStep(VkCommandBuffer cmd, const StepInput& input, int max_cycles) {
    if (!gpu_) throw std::logic_error("Simulation::recordStep: the CPU reference records nothing");
    gpu_->recordStep(cmd, input, max_cycles);
    ++steps_;
    ++flow_steps_;
    if (gpu_burst_) {
        gpu_burst_->setFilm(gpu_->currentState());
        if (const auto rupture = burst_->rupturePush()) gpu_burst_->recordSeed(cmd, *rupture);
    }
}

std::optional<glm::dvec3> Simulation::scheduledBurst() { return burst_ ? burst_->duePoke(flowClock()) : std::nullopt; }

bool Simulation::ruptureFound() {
    return gpu_burst_ && !burst_->started() && burst_->ruptureFound(flowClock(), gpu_burst_->seeded(), filmCells());
}

void Simulation::recordBurst(VkCommandBuffer cmd, double seconds) {
    if (!gpu_burst_) throw std::logic_error("Simulation::recordBurst: no burst on the GPU");
    for (const gpu::BurstPush& p : burst_->plan(seconds)) gpu_burst_->recordSubStep(cmd, p);
}

const VkBufferUsageFlags Simulation::kDrawnUsage = GpuBurstEngine::kDrawUsage;

VkDeviceSize Simulation::drawnBytes() const { return GpuBurstEngine::drawBytes(grid_); }

void Simulation::recordDrawn(VkCommandBuffer cmd, const vk::Buffer& drawn) {
    if (!gpu_) throw std::logic_error("Simulation::recordDrawn: the CPU reference records nothing");
    if (burstStart()) gpu_burst_->recordDraw(cmd, burst_->clock().push(burst_->clock().clock()), drawn);
    else gpu_->recordCopyForDrawing(cmd, drawn);
}

void Simulation::recordDraw(VkCommandBuffer cmd, const vk::Buffer& drawn, const OrbitCamera& camera, VkImage image, VkImageView view,
                            VkExtent2D extent, bool droplets) {
    BubbleRenderer& r = renderer();
    r.settings().burst = burstStart().has_value(); // its record keeps what it swept gone, after it too
    r.settings().droplets = bursting() && droplets && burst_params_.droplets ? uint32_t(grid_.cellCount()) : 0u;
    r.record(cmd, drawn, grid_.n, camera, image, view, extent);
}

} // namespace bubble
