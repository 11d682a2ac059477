#pragma once
// One soap film simulated and drawn: the scene, its limit surface and fluid grid, the solver (the
// GPU's, or the CPU reference), the burst and, made on first use, the renderer. Every command and
// the Python module drive the flow through it.
#include "burst/burst_clock.h"
#include "burst/burst_engine.h"
#include "burst/film_burst.h"
#include "export/film_gltf.h"
#include "export/film_mesh.h"
#include "export/thickness_atlas.h"
#include "fluid/flow_bounds.h"
#include "fluid/fluid_solver.h"
#include "fluid/fluid_state.h"
#include "render/bubble_renderer.h"
#include "render/image_output.h"
#include "simulation/film_shapes.h"
#include "simulation/simulation_settings.h"
#include "subdiv/subdivision_surface.h"
#include "vk/buffer.h"
#include "vk/context.h"
#include "vk/image.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bubble {

class GpuFluidSolver;
class GpuBurstEngine;

// The scene's films (its mesh nodes' settings) over the surface's patches, for
// FluidParams::films; InputError naming the scene `name` beyond BUBBLE_MAX_FILMS.
std::vector<FilmOverrides> sceneFilmOverrides(const SceneSettings& scene, const SubdivisionSurface& surface, const std::string& name);

class Simulation {
public:
    // Reads the scene, resolves the settings over it (InputError, SettingError), builds the grid
    // and the solver from the scene's initial film. Warnings go to settings.warn.
    explicit Simulation(SimulationSettings settings);
    // The same on a device the caller made and shares (a window's, with its surface's
    // extensions; one that runs other work besides): GPU runs only.
    Simulation(SimulationSettings settings, std::shared_ptr<vk::Context> context);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    // The surface moved over the same cage (`cage` in LimitSurface::cagePositions' order, as
    // SubdivisionSurface::cageFromSoup gives it from a MeshRig's pose): the grid's geometry is
    // made again over its topology, the film is carried onto it (carryFilm: a cell keeps its
    // liquid and surfactant, so a stretched film thins), and the solver, the burst and the
    // renderer follow it.
    void reshape(const std::vector<glm::dvec3>& cage);
    // The animation that plays (an index into the scene's MeshRig::animations(); nullopt: the
    // surface stands still). Each flow step ends on its pose at the flow's new time.
    std::optional<size_t> animation() const { return animation_; }
    // `n` steps: flow steps, or while the film bursts (the flow stands still) the burst's clock a
    // time step on. Returns the last flow step's report (empty when none was a flow step).
    StepReport step(long n = 1);
    // One flow step (stirred by `input`'s splats), or the burst's clock `seconds` on (what
    // `render`'s frames do with its slowdown).
    StepReport flowStep(const StepInput& input = {});
    void advanceBurst(double seconds);
    // While the film bursts the flow stands still; in a scene of several films the others flow
    // on once the burst's front has stopped (its own film swept, the others out of its reach),
    // and the burst's record keeps what it swept gone. One burst a run.
    bool bursting() const;
    bool flowResumed() const;
    bool gone() const;

    // New physics from the next step on, the grid's resolution and the films as they are (what an
    // interactive client edits while the film flows): a burst not begun yet takes the new
    // rupture thickness and burst settings, and the flow's clock runs on at a new dt.
    void setPhysics(const FluidParams& params, const BurstParams& burst);
    // Back to the start: the scene's initial film under the physics now (a new thickness range
    // with them), no burst.
    void reset();
    // What has left the flow's bounds (flow_bounds.h) in its state now, empty where nothing has:
    // for a client that goes on after a diverged flow (reset) instead of failing.
    std::string flowProblem() const;

    // The film under a ray (world coordinates, `direction` of unit length), on the renderer's
    // tessellation (made with renderer()): the nearest hit and the film it lies on (films()' index).
    struct FilmHit {
        glm::vec3 point;
        int film;
    };
    std::optional<FilmHit> filmAt(glm::vec3 origin, glm::vec3 direction);
    // The film bursts from the surface point nearest `world`, now (settings.burst).
    void burstAt(glm::dvec3 world);

    // For a client that records its frames' work itself (the viewer: a frame's steps run while
    // the one before is drawn). GPU only; no command buffer of these may be in flight when the
    // calls above change the state.
    // One flow step recorded into `cmd` (`max_cycles` V-cycles of the pressure solve at most, -1:
    // the cap; GpuFluidSolver::recordStep), and the burst's rupture check after it: the host
    // learns what that found frames later (ruptureFound).
    void recordStep(VkCommandBuffer cmd, const StepInput& input = {}, int max_cycles = -1);
    // What step() finds after each step, for the steps recorded: the scene's scheduled burst
    // point once its time has come (once; burstAt it), and whether the rupture checks of the
    // frames done so far found the film thinned through (once: the burst then begins; a frame or
    // two after the step that thinned it).
    std::optional<glm::dvec3> scheduledBurst();
    // Whether the surface moves by itself (an animation plays, or the shape has dynamics).
    bool surfaceMoves() const { return animation_.has_value() || shapes_ != nullptr; }
    // The surface moved on by `steps` flow steps, as flowStep() moves it after each (the
    // animation's pose at the steps' end, or the shape's dynamics stepped once for each), the
    // film carried onto it; nothing where the surface stands still. A client that records its
    // steps calls it once they have run (no command buffer of them in flight).
    void moveSurfaceOn(int steps);
    // A push on the shape along the normal at the surface point nearest `world` (scene units),
    // at `speed` m/s (positive: inwards), as --poke gives at the start; InputError without shape
    // dynamics.
    void pokeShape(glm::dvec3 world, double speed);
    bool ruptureFound();
    // The burst's passes for `seconds` of its clock.
    void recordBurst(VkCommandBuffer cmd, double seconds);
    // The film as it is drawn now (the flow's state, or with the burst what it has left) copied
    // into `drawn`, a buffer of drawnBytes() and kDrawnUsage that later steps never write.
    void recordDrawn(VkCommandBuffer cmd, const vk::Buffer& drawn);
    VkDeviceSize drawnBytes() const;
    static const VkBufferUsageFlags kDrawnUsage;
    // The renderer as renderer() makes it, drawing into images of `format` instead (a window's
    // swapchain's); draw() and render() need it in kDisplayFormat.
    BubbleRenderer& renderer(VkFormat format, const RenderSettings& settings, const std::string& environment);
    // `drawn` (the film as recordDrawn copied it, or the solver's current state while no burst
    // has begun) drawn by the renderer with `camera` into `image`; with `droplets`, the
    // bursting rim's droplets too.
    void recordDraw(VkCommandBuffer cmd, const vk::Buffer& drawn, const OrbitCamera& camera, VkImage image, VkImageView view,
                    VkExtent2D extent, bool droplets = true);

    const SimulationSettings& settings() const { return settings_; }
    const SceneSettings& scene() const { return scene_file_.settings; }
    const FluidParams& params() const { return params_; }
    const BurstParams& burstParams() const { return burst_params_; }
    const SubdivisionSurface& surface() const { return surface_; }
    const FluidGrid& grid() const { return grid_; }
    vk::Context* context() { return context_.get(); } // null with the CPU reference
    GpuFluidSolver* gpuSolver() { return gpu_; }       // null with the CPU reference
    // The run's record (version, scene, model, seed, physics), as outputs keep it.
    nlohmann::json runRecord() const;

    // The flow's state now.
    FluidState state() const;
    // Simulated time: the flow's, or the burst's start and its clock since.
    double time() const;
    // Steps of the flow since the state's start (a checkpoint's steps included).
    uint64_t totalSteps() const { return start_.steps + flow_steps_; }
    uint64_t flowSteps() const { return flow_steps_; } // since the state's start
    // When the film began to burst (simulated s); nullopt while it has not.
    std::optional<double> burstStart() const;
    // How far the burst has run in its own time (s; 0 before it begins).
    double burstClock() const { return burst_ ? burst_->clock().clock() : 0.0; }
    // Per interior cell, patch by patch, row by row (patch, j, i): thickness (nm), surfactant
    // (mol/m^2), world velocity (m/s) and world position (m).
    std::vector<float> thicknessNm() const;
    std::vector<float> surfactant() const;
    std::vector<glm::dvec3> velocityWorld() const;
    std::vector<glm::dvec3> cellPositions() const;
    // `simulate --dump-cells`: one CSV row per interior cell, SI units, world coordinates; the
    // burst's arrival time (simulated s) where its front has passed, else empty.
    std::string cellTable() const;

    // The film's figures now (the flow's guard checks them first: a diverged flow throws); with
    // `above_nm`, the fraction thicker than it.
    struct Figures {
        FilmFigures film;
        FilmPattern pattern;
        BurstFigures burst;
        double time_s = 0;
        // The surface now: its area, its bounding box's sides (world metres), and the film's surface
        // tension, the area-weighted mean of sigma_a - R T G over both faces' area.
        double area_m2 = 0;
        glm::dvec3 extent_m{0.0};
        double surface_tension_n_per_m = 0;
        // The same of each film (filmPhysics's order, the scene's node order).
        std::vector<FilmFigures> films;
        std::vector<BurstFigures> film_bursts;
    };
    // The scene's films: nodes, names, and their patch ranges in the grid.
    const std::vector<SoupFilm>& films() const { return surface_.films; }
    std::vector<FilmPhysics> filmRanges() const { return filmPhysics(params_, grid_.patches); }
    Figures figures(double above_nm = INFINITY) const;
    // The flow's guard on the film now: throws when the flow has diverged.
    void checkFlow() const;
    // `simulate`'s statistics: the run's record, the film's figures, the burst's and the solver's.
    nlohmann::json stats() const;

    // Checkpoints (fluid_state.h): what this run's must match, and the state written or resumed.
    CheckpointInfo checkpointInfo() const;
    void saveState(const std::string& path, const CheckpointInfo& info) const;
    void saveState(const std::string& path) const { saveState(path, checkpointInfo()); }
    void loadState(const std::string& path, const CheckpointInfo& info);
    void loadState(const std::string& path) { loadState(path, checkpointInfo()); }

    // What the renderer draws into: the display-referred image, sRGB-encoded as it is written.
    static constexpr VkFormat kDisplayFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
    // The renderer, made on first call with these settings and environment image (later calls
    // return it, its surface made again where the surface has moved since). GPU only.
    BubbleRenderer& renderer(const RenderSettings& settings = {}, const std::string& environment = {});
    // The film as it is now (or bursting) drawn with `camera` into `target`; with `droplets`, the
    // burst's droplets too; `for_readback` leaves the colour image ready to be read back.
    void draw(const OrbitCamera& camera, const vk::OffscreenTarget& target, bool droplets = true, bool for_readback = true);
    // `points` of the surface now, with what a moving surface will reach: an animation's every
    // pose, a squashed shape's ringing out the other way. What the scene's camera frames.
    std::vector<glm::vec3> framed(std::vector<glm::vec3> points) const;
    // The scene's camera for an image of `aspect` (width / height): the file's, or one framing the
    // bubble (framed: as far as it moves).
    OrbitCamera camera(float aspect);
    // An image of the film with the scene's camera: the tone-mapped display RGBA, linear (a PNG
    // applies the sRGB curve; alpha the coverage), row-major from the top-left; or written to a
    // PNG at `path`, the run's settings in its metadata.
    // `transparent`: no sky, ground or pillars behind the film (alpha: the film's coverage), as
    // `render --background none`.
    std::vector<float> render(int width, int height, bool transparent = false);
    void render(const std::string& path, int width, int height, bool transparent = false);

    // `bubble export`: the limit surface tessellated (`tessellation` quads a patch side, welded,
    // UVs into the thickness atlas; later calls return the same mesh, made again in place once
    // the surface has moved), the scene's camera and sun as the file's, and `state` (the film
    // now: state()) as a glTF binary with its thickness texture (`texture_bits` 8 or 16), the
    // atlas and texture it made. GPU only.
    const FilmMesh& exportMesh(uint32_t tessellation = 16);
    FilmExportView exportView();
    std::string exportGlb(const FluidState& state, uint32_t tessellation = 16, int texture_bits = 16, ThicknessAtlas* atlas = nullptr,
                          FilmTexture* texture = nullptr);

private:
    FluidGrid checkedGrid() const; // within the memory limit (InputError)
    SubdivisionSurface posedSurface() const; // the scene's, posed as the animation is at time 0
    std::vector<glm::dvec3> cageAt(double seconds) const; // the animation's pose
    double poseTime() const { return double(totalSteps()) * params_.dt; } // what an animation's pose follows: the step count
    void moveSurface(const std::vector<glm::dvec3>& cage); // the geometry alone: the state is set after
    void reshape(const std::vector<glm::dvec3>& cage, FluidState state); // `state`: the film now, read already
    void restart(const FluidState& state);
    std::vector<glm::vec4> burstRecord() const;
    double timeAfterFlow(double flow_time) const; // the simulated time, after the flow's time `flow_time`
    double flowClock() const { return start_.time + double(flow_steps_) * params_.dt; } // the flow's simulated time
    FilmBurst::FilmCells filmCells() { return [this] { return solver_->state().cells; }; }
    void handFilmToBurst(); // the burst reads the film where the solver keeps it now
    void makeBurst(); // with the physics now

    SimulationSettings settings_;
    SceneFile scene_file_;
    FluidParams params_;
    CheckpointInfo start_geometry_; // what checkpoints record of the grid
    BurstParams burst_params_;
    std::optional<size_t> animation_;
    SubdivisionSurface surface_;
    FluidGrid grid_;
    std::shared_ptr<vk::Context> context_;
    std::unique_ptr<FluidSolver> solver_;
    GpuFluidSolver* gpu_ = nullptr;
    // The burst reads the film where the solver keeps it: the GPU's current state buffer, or a
    // host copy of the reference's state.
    std::vector<glm::vec4> host_film_;
    std::unique_ptr<BurstEngine> burst_engine_;
    GpuBurstEngine* gpu_burst_ = nullptr;
    std::unique_ptr<FilmBurst> burst_;
    FluidState start_;
    FilmFigures first_;
    std::vector<FilmFigures> first_films_;
    std::unique_ptr<FlowGuard> guard_;
    long steps_ = 0;          // step()'s steps since the start
    uint64_t flow_steps_ = 0; // of them, flow steps
    double iterations_ = 0;   // pressure V-cycles
    long capped_steps_ = 0;   // the solve stopped at its V-cycle cap short of the residual
    std::vector<double> step_ms_;
    std::vector<double> reshape_ms_; // reshape's wall time: the surface moved, the film carried
    std::unique_ptr<BubbleRenderer> renderer_;
    bool renderer_surface_stale_ = false;
    std::unique_ptr<vk::Buffer> burst_drawn_;
    std::unique_ptr<vk::OffscreenTarget> target_; // render()'s
    VkFormat renderer_format_ = kDisplayFormat;   // what renderer_ draws into
    std::unique_ptr<FilmMesh> export_mesh_;
    uint32_t export_tessellation_ = 0;
    bool export_mesh_stale_ = false;
    std::unique_ptr<FilmShapes> shapes_;
    std::vector<double> shape_start_; // its state at the start, what reset() brings back // the shape's own dynamics (null: off): after each flow step, then reshape()
};

} // namespace bubble
