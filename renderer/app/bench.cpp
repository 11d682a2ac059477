// `bubble bench`: what the device costs, and the figures later subsystems add.
#include "app/bench.h"

#include "app/commands.h"
#include "base/atomic_file.h"
#include "film/film_lut.h"
#include "fluid/gpu_solver.h"
#include "render/bubble_renderer.h"
#include "render/image_output.h"
#include "scene/gltf_writer.h"
#include "simulation/simulation.h"
#include "subdiv/subdivision_surface.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/frames.h"
#include "vk/image.h"
#include "vk/pipeline.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>
#include <sys/wait.h>
#include <unistd.h>

namespace bubble {

namespace {

const CommandSpec kBenchSpec{"bench",
                             "[options]",
                             "Run the benchmarks; each figure is a median over repeated runs after a warm-up.",
                             {
                                 {"--json", "", "print a JSON array of {name, value, unit, runs, device}"},
                                 {"--filter", "PREFIX", "only figures whose name starts with PREFIX"},
                             },
                             0};

// The settings of the viewer and of PNG frames, which show the display image only.
RenderSettings displayOnly() {
    RenderSettings settings;
    settings.whole_hdr = false;
    return settings;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

constexpr int kWarmup = 5;
constexpr int kRuns = 31;

std::vector<BenchFigure> deviceCosts(const std::shared_ptr<vk::Context>& shared) {
    vk::Context& context = *shared;
    std::vector<BenchFigure> figures;
    const VkDevice device = context.device();

    // One empty dispatch between two timestamps: the GPU-side cost of a dispatch.
    const auto shader = vk::loadShader(device, "vk/empty.comp");
    const auto layout = vk::makePipelineLayout(context, {}, 0, 0);
    const auto pipeline = vk::makeComputePipeline(context, layout, shader);
    vk::GpuTimer timer(context, 2);
    vk::FrameRing ring(context, 1);
    const double dispatch_us = medianOf(kWarmup, kRuns, [&] {
        VkCommandBuffer cmd = ring.begin();
        timer.reset(cmd);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        timer.write(cmd, 0);
        vkCmdDispatch(cmd, 1, 1, 1);
        timer.write(cmd, 1);
        ring.submit();
        ring.waitAll();
        const auto t = timer.read(2);
        return timer.milliseconds(t[0], t[1]) * 1000.0;
    });
    figures.push_back({"vk.empty_dispatch_us", dispatch_us, "us", kRuns});

    // Submitting an empty command buffer and waiting for its fence, timed on the CPU.
    const double submit_us = medianOf(kWarmup, kRuns, [&] {
        const auto start = std::chrono::steady_clock::now();
        ring.begin();
        ring.submit();
        ring.waitAll();
        return secondsSince(start) * 1e6;
    });
    figures.push_back({"vk.submit_wait_us", submit_us, "us", kRuns});

    // Reading back a 1280x720 HDR frame (RGBA16F), the headless path's copy.
    vk::OffscreenTarget target(context, 1280, 720);
    context.submitOnce([&](VkCommandBuffer cmd) {
        const float clear[4] = {0.5f, 0.5f, 0.5f, 1.0f};
        target.beginRendering(cmd, clear);
        target.endRendering(cmd);
    });
    const double readback_ms = medianOf(2, 11, [&] {
        const auto start = std::chrono::steady_clock::now();
        const auto pixels = vk::readbackImage(context, target.color(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        return secondsSince(start) * 1e3;
    });
    figures.push_back({"vk.readback_1280x720_ms", readback_ms, "ms", 11});
    return figures;
}

std::vector<BenchFigure> filmTables(const std::shared_ptr<vk::Context>&) {
    const Colorimetry colorimetry("D65");
    const double bake_ms = medianOf(2, 11, [&] {
        const auto start = std::chrono::steady_clock::now();
        const FilmLuts luts = bakeFilmLuts(colorimetry);
        return secondsSince(start) * 1e3;
    });
    return {{"film.lut_bake_ms", bake_ms, "ms", 11}};
}

// Load, validate, weld, recover quads and build the patch table for a 10,000-face mesh.
std::vector<BenchFigure> meshBuild(const std::shared_ptr<vk::Context>&) {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    makeTorusMesh(125, 80, positions, indices); // 10,000 quads as 20,000 triangles
    const auto path = std::filesystem::temp_directory_path() / ("bubble_bench_" + std::to_string(getpid()) + ".glb");
    writeGlb(path.string(), positions, indices);
    const double ms = medianOf(1, 5, [&] {
        const auto start = std::chrono::steady_clock::now();
        const SubdivisionSurface surface = loadSubdivisionSurface(path.string());
        if (surface.limit.patchCount() != 10000) throw std::runtime_error("mesh benchmark: wrong patch count");
        return secondsSince(start) * 1e3;
    });
    std::filesystem::remove(path);
    return {{"mesh.build_ms.10k_faces", ms, "ms", 5}};
}

// The scenes the figures are measured on.
std::string cubeScene() { return BUBBLE_DEFAULT_SCENE; }
std::string bubbleScene() { return (std::filesystem::path(BUBBLE_DEFAULT_SCENE).parent_path() / "bubble.gltf").string(); }

// A figure's set-up: `scene` with its own physics (`model` instead, where given) at `resolution`
// cells a side, on the bench's device (null: the CPU reference), without the burst unless asked
// for: the figures time the flow and the drawing alone.
std::unique_ptr<Simulation> benchSimulation(const std::shared_ptr<vk::Context>& context, const std::string& scene, uint32_t resolution,
                                            std::optional<FilmModel> model = std::nullopt, bool burst = false) {
    SimulationSettings settings;
    settings.scene = scene;
    settings.set("resolution", resolution);
    settings.model = model;
    settings.burst = burst;
    settings.cpu = !context;
    return std::make_unique<Simulation>(std::move(settings), context);
}

// The bubble's film is past its start-up after this many steps (5 simulated seconds): from a
// fresh film its solve takes two V-cycles a step for about 2.5 s, then one (1.08 a step on
// average over a minute of film), where the cube's film settles within 25 steps.
constexpr int kBubbleStartUpSteps = 300;

// Steps per second of the flow on the GPU (`name`) and of the CPU reference (name.cpu_reference)
// in the same run, after `warmup` steps; with `start_up` > 0 also the GPU's over the film's first
// steps (name.start_up, the median of `runs` after `start_up`), on the way there. The GPU's
// simulation is left for more figures.
std::unique_ptr<Simulation> stepRates(const std::shared_ptr<vk::Context>& context, const std::string& scene, uint32_t resolution,
                                      std::optional<FilmModel> model, const std::string& name, int warmup, int runs,
                                      std::vector<BenchFigure>& figures, int start_up = 0) {
    auto gpu = benchSimulation(context, scene, resolution, model);
    auto gpuStep = [&] {
        gpu->flowStep();
        return gpu->gpuSolver()->lastStepMilliseconds();
    };
    if (start_up > 0) figures.push_back({name + ".start_up", 1000.0 / medianOf(start_up, runs, gpuStep), "steps/s", runs});
    const double gpu_ms = medianOf(std::max(0, warmup - (start_up > 0 ? start_up + runs : 0)), runs, gpuStep);
    figures.push_back({name, 1000.0 / gpu_ms, "steps/s", runs});
    const auto cpu = benchSimulation(nullptr, scene, resolution, model);
    const double cpu_ms = medianOf(warmup, runs, [&] {
        const auto start = std::chrono::steady_clock::now();
        cpu->flowStep();
        return secondsSince(start) * 1e3;
    });
    figures.push_back({name + ".cpu_reference", 1000.0 / cpu_ms, "steps/s", runs});
    return gpu;
}

// Steps per second of the surface flow on the cube, GPU and CPU reference in the same run; at
// 64 cells a side Stam's model besides the default chemomechanical film.
std::vector<BenchFigure> simulateRates(const std::shared_ptr<vk::Context>& context) {
    std::vector<BenchFigure> figures;
    for (uint32_t n : {32u, 64u, 128u, 256u}) {
        const int runs = n <= 64 ? 31 : n <= 128 ? 5 : 3;
        const int warmup = n <= 64 ? 20 : 3; // past the start-up transient
        const std::string name = "simulate.steps_per_s.cube." + std::to_string(n);
        const auto sim = stepRates(context, cubeScene(), n, std::nullopt, name, warmup, runs, figures);
        figures.push_back({"simulate.gpu_memory_mb.cube." + std::to_string(n), sim->gpuSolver()->gpuBytes() / 1048576.0, "MiB", 1});
        if (n == 64) {
            stepRates(context, cubeScene(), n, FilmModel::Stam, name + ".stam", warmup, runs, figures);
            // Stirred all along, as in the viewer while the mouse drags: the pressure solve works
            // harder than in the film's own slow flow.
            const FluidGrid& grid = sim->grid();
            StepInput stir;
            stir.splats.push_back({glm::vec3(grid.cell_pos[grid.index(0, int(n / 2), int(n / 2))]), 0.3f, {0.0f, 20.0f, 10.0f}});
            const double stirred_ms = medianOf(3, runs, [&] {
                sim->flowStep(stir);
                return sim->gpuSolver()->lastStepMilliseconds();
            });
            figures.push_back({name + ".stirred", 1000.0 / stirred_ms, "steps/s", runs});
        }
    }
    return figures;
}

// The 54-patch bubble at the viewer's CPU-device resolution, both models: the film past its
// start-up, and (.start_up) over its first steps.
std::vector<BenchFigure> bubbleRates(const std::shared_ptr<vk::Context>& context) {
    std::vector<BenchFigure> figures;
    stepRates(context, bubbleScene(), 32, std::nullopt, "simulate.steps_per_s.bubble.32", kBubbleStartUpSteps, 31, figures, 20);
    stepRates(context, bubbleScene(), 32, FilmModel::Stam, "simulate.steps_per_s.bubble.32.stam", 20, 31, figures);
    return figures;
}

// The viewer's loop on the 54-patch bubble at 1280x720: a flow step (its own settings, the
// viewer's CPU-device resolution) and a frame of the viewer's first view (the scene's camera and
// lighting), past the flow's start-up (kBubbleStartUpSteps); `.framed`: the bubble framed whole
// instead (a smaller picture: the figure earlier versions reported).
std::vector<BenchFigure> bubbleViewRate(const std::shared_ptr<vk::Context>& context) {
    const auto sim = benchSimulation(context, bubbleScene(), 32);
    sim->step(kBubbleStartUpSteps);
    RenderSettings settings = displayOnly();
    applySceneLighting(sim->scene(), settings);
    settings.exposure = float(sim->scene().exposure);
    const BubbleRenderer& renderer = sim->renderer(settings);
    glm::vec3 centre;
    float radius;
    boundingSphere(renderer.vertices(), centre, radius);
    vk::OffscreenTarget target(*context, 1280, 720);
    std::vector<BenchFigure> figures;
    for (const auto& [name, camera] : {std::pair{std::string("view.fps.bubble.1280x720"), sceneCamera(sim->scene(), renderer.vertices())},
                                       std::pair{std::string("view.fps.bubble.1280x720.framed"), frameSphere(centre, radius)}}) {
        auto millisecondsOf = [&](int warmup, bool step, bool draw) {
            return medianOf(warmup, 11, [&] {
                const auto start = std::chrono::steady_clock::now();
                context->submitOnce([&](VkCommandBuffer cmd) {
                    if (step) sim->recordStep(cmd, {}, GpuFluidSolver::kInteractiveCycles);
                    if (draw) sim->recordDraw(cmd, sim->gpuSolver()->currentState(), camera, target.color().get(), target.color().view(), {1280, 720});
                });
                return secondsSince(start) * 1e3;
            });
        };
        figures.push_back({name, 1000.0 / millisecondsOf(10, true, true), "fps", 11});
        // Its two halves on their own: what a frame of the viewer spends where.
        figures.push_back({name + ".step_ms", millisecondsOf(3, true, false), "ms", 11});
        figures.push_back({name + ".frame_ms", millisecondsOf(3, false, true), "ms", 11});
    }
    return figures;
}

// The bubble deforming: squashed by 0.8 and let go with shape dynamics on, it rings for seconds,
// so every step moves the surface and carries the film onto it. A flow step's wall time with
// that (.reshape_ms: the geometry made again and the film carried, alone), and a frame of the
// viewer's loop: its step, the surface followed, the draw.
std::vector<BenchFigure> deformingRates(const std::shared_ptr<vk::Context>& context) {
    SimulationSettings settings;
    settings.scene = bubbleScene();
    settings.set("resolution", 32);
    settings.set("squash", 0.8);
    settings.shape_dynamics = true;
    settings.burst = false;
    Simulation sim(std::move(settings), context);
    std::vector<BenchFigure> figures;
    const double step_ms = medianOf(10, 21, [&] {
        const auto start = std::chrono::steady_clock::now();
        sim.flowStep();
        return secondsSince(start) * 1e3;
    });
    figures.push_back({"simulate.steps_per_s.bubble.32.deforming", 1000.0 / step_ms, "steps/s", 21});
    figures.push_back({"simulate.reshape_ms.bubble.32.deforming", sim.stats()["reshape_ms_median"].get<double>(), "ms", 21});
    RenderSettings render = displayOnly();
    applySceneLighting(sim.scene(), render);
    const OrbitCamera camera = sceneCamera(sim.scene(), sim.renderer(render).vertices());
    vk::OffscreenTarget target(*context, 1280, 720);
    const double frame_ms = medianOf(3, 11, [&] {
        const auto start = std::chrono::steady_clock::now();
        context->submitOnce([&](VkCommandBuffer cmd) { sim.recordStep(cmd, {}, GpuFluidSolver::kInteractiveCycles); });
        sim.moveSurfaceOn(1);
        context->submitOnce([&](VkCommandBuffer cmd) {
            sim.recordDraw(cmd, sim.gpuSolver()->currentState(), camera, target.color().get(), target.color().view(), {1280, 720});
        });
        return secondsSince(start) * 1e3;
    });
    figures.push_back({"view.fps.bubble.1280x720.deforming", 1000.0 / frame_ms, "fps", 11});
    return figures;
}

// A mesh of thousands of patches (a torus of 64 x 32 quads) at 16 cells a side: where the
// pressure solve's coarsest level holds 8,192 cells and a whole-surface coupling.
std::vector<BenchFigure> manyPatchRates(const std::shared_ptr<vk::Context>& context) {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    makeTorusMesh(64, 32, positions, indices);
    const auto path = std::filesystem::temp_directory_path() / ("bubble_bench_torus_" + std::to_string(getpid()) + ".glb");
    writeGlb(path.string(), positions, indices);
    std::vector<BenchFigure> figures;
    stepRates(context, path.string(), 16, std::nullopt, "simulate.steps_per_s.torus2048.16", 2, 5, figures);
    std::filesystem::remove(path);
    return figures;
}

// A frame of `bubble export` against a frame of `bubble render` on the bubble at 64 cells a side,
// wall clock in one run: a flow step, then the state downloaded and written as a .glb (atlas,
// 16-bit PNG, glTF), or drawn at 1280x720, read back and written as a PNG.
std::vector<BenchFigure> exportCosts(const std::shared_ptr<vk::Context>& context) {
    const auto sim = benchSimulation(context, bubbleScene(), 64);
    const auto dir = std::filesystem::temp_directory_path();
    const std::string tag = std::to_string(getpid());
    sim->exportMesh(16); // tessellated once, as `bubble export` does
    const std::string glb = (dir / ("bubble_bench_" + tag + ".glb")).string();
    const int runs = 7;
    const double export_s = medianOf(2, runs, [&] {
        const auto start = std::chrono::steady_clock::now();
        sim->flowStep();
        writeFileAtomically(glb, sim->exportGlb(sim->state()));
        return secondsSince(start);
    });
    std::filesystem::remove(glb);

    const BubbleRenderer& renderer = sim->renderer(displayOnly());
    vk::OffscreenTarget target(*context, 1280, 720, Simulation::kDisplayFormat);
    glm::vec3 centre;
    float radius;
    boundingSphere(renderer.vertices(), centre, radius);
    const OrbitCamera camera = frameSphere(centre, radius);
    const std::string png = (dir / ("bubble_bench_" + tag + ".png")).string();
    const double render_s = medianOf(2, runs, [&] {
        const auto start = std::chrono::steady_clock::now();
        sim->flowStep();
        sim->draw(camera, target);
        writeImage(png, 1280, 720, target.readbackRgba(*context));
        return secondsSince(start);
    });
    std::filesystem::remove(png);
    return {{"export.seconds_per_frame.bubble.64", export_s, "s", runs},
            {"render.seconds_per_frame.bubble.64", render_s, "s", runs},
            {"export.frame_cost_vs_render.bubble.64", export_s / render_s, "x", runs}};
}

// The bubble pass alone (GPU timestamps), the viewer's loop (one flow step and a frame, wall
// clock), and the peak resident memory of a `bubble render` run.
std::vector<BenchFigure> renderCosts(const std::shared_ptr<vk::Context>& shared) {
    vk::Context& context = *shared;
    std::vector<BenchFigure> figures;
    const auto sim = benchSimulation(shared, cubeScene(), 64);
    BubbleRenderer& renderer = sim->renderer(displayOnly());
    const vk::Buffer& state = sim->gpuSolver()->currentState();
    glm::vec3 centre;
    float radius;
    boundingSphere(renderer.vertices(), centre, radius);
    const OrbitCamera camera = frameSphere(centre, radius);
    vk::GpuTimer timer(context, 2);
    // The bubble pass with its default anti-aliasing, and without (the cost of the samples).
    RenderSettings no_aa = displayOnly();
    no_aa.samples = 1;
    BubbleRenderer aliased(context, sim->surface().limit, sceneFilmLuts(sim->scene()), Simulation::kDisplayFormat, no_aa);
    for (auto [r, name] : {std::pair{&renderer, "render.frame_ms.cube.1280x720"}, std::pair{&aliased, "render.frame_ms.cube.1280x720.samples_1"}}) {
        vk::OffscreenTarget target(context, 1280, 720);
        const double ms = medianOf(2, 11, [&] {
            context.submitOnce([&](VkCommandBuffer cmd) {
                timer.reset(cmd);
                timer.write(cmd, 0);
                r->record(cmd, state, sim->grid().n, camera, target.color().get(), target.color().view(), {1280, 720});
                timer.write(cmd, 1);
            });
            const auto t = timer.read(2);
            return timer.milliseconds(t[0], t[1]);
        });
        figures.push_back({name, ms, "ms", 11});
    }
    {
        vk::OffscreenTarget target(context, 960, 540);
        // Past the flow's start-up (its first solves start from nothing): the viewer's own pace.
        const double ms = medianOf(10, 11, [&] {
            const auto start = std::chrono::steady_clock::now();
            context.submitOnce([&](VkCommandBuffer cmd) {
                sim->recordStep(cmd, {}, GpuFluidSolver::kInteractiveCycles); // as the viewer does
                sim->recordDraw(cmd, sim->gpuSolver()->currentState(), camera, target.color().get(), target.color().view(), {960, 540});
            });
            return secondsSince(start) * 1e3;
        });
        figures.push_back({"view.fps.cube.960x540", 1000.0 / ms, "fps", 11});
    }
    {
        // The viewer's loop while the film bursts (poked at its top): the burst's sub-steps for
        // a frame at the default slowdown, its drawn state, droplets and all.
        vk::OffscreenTarget target(context, 960, 540);
        const auto bursting = benchSimulation(shared, cubeScene(), 64, std::nullopt, true);
        bursting->renderer(displayOnly());
        const vk::Buffer drawn(context, bursting->drawnBytes(), Simulation::kDrawnUsage, vk::MemoryUse::GpuOnly);
        bursting->burstAt(glm::dvec3(0, 2, 0));
        const double frame_s = bursting->params().dt / bursting->burstParams().slowdown;
        const double ms = medianOf(10, 11, [&] {
            const auto start = std::chrono::steady_clock::now();
            context.submitOnce([&](VkCommandBuffer cmd) {
                bursting->recordBurst(cmd, frame_s);
                bursting->recordDrawn(cmd, drawn);
                bursting->recordDraw(cmd, drawn, camera, target.color().get(), target.color().view(), {960, 540});
            });
            return secondsSince(start) * 1e3;
        });
        figures.push_back({"view.fps.burst.960x540", 1000.0 / ms, "fps", 11});
    }
    // Child `bubble render` runs: the peak RSS of one frame, and the cost of a frame of a
    // 24-frame PNG sequence of the bubble (its wall time less a 1-frame run's, over 23). The
    // peak is the child's own VmHWM, read while it runs: its ru_maxrss would start from this
    // process's size at the fork (the kernel folds the old address space's peak in at exec).
    const auto scratch = std::filesystem::temp_directory_path() / ("bubble_bench_" + std::to_string(getpid()));
    auto peakKiB = [](pid_t pid) {
        std::ifstream status("/proc/" + std::to_string(pid) + "/status");
        std::string line;
        while (std::getline(status, line))
            if (line.rfind("VmHWM:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
        return 0L;
    };
    auto runRender = [&](std::vector<std::string> options, long* peak_kib) {
        const auto start = std::chrono::steady_clock::now();
        const pid_t child = fork();
        if (child == 0) {
            if (!freopen("/dev/null", "w", stdout)) _exit(127);
            std::vector<char*> argv{const_cast<char*>("bubble"), const_cast<char*>("render")};
            for (std::string& o : options) argv.push_back(o.data());
            argv.push_back(nullptr);
            execv("/proc/self/exe", argv.data());
            _exit(127);
        }
        int status = 0;
        pid_t done = 0;
        while (child > 0 && (done = waitpid(child, &status, peak_kib ? WNOHANG : 0)) == 0) {
            *peak_kib = std::max(*peak_kib, peakKiB(child)); // it only grows: the last read is within 10 ms of the end
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        const bool ok = child > 0 && done == child && WIFEXITED(status) && WEXITSTATUS(status) == 0;
        return ok ? secondsSince(start) : -1.0;
    };
    long peak_kib = 0;
    if (runRender({"--size", "1280x720", "--out", (scratch / "rss.png").string()}, &peak_kib) > 0 && peak_kib > 0)
        figures.push_back({"render.peak_rss_mb", peak_kib / 1024.0, "MiB", 1});
    const std::string bubble = (std::filesystem::path(BUBBLE_DEFAULT_SCENE).parent_path() / "bubble.gltf").string();
    const double one = runRender({bubble, "--size", "1280x720", "--prewarm", "0", "--out", (scratch / "one.png").string()}, nullptr);
    const double sequence = runRender({bubble, "--size", "1280x720", "--prewarm", "0", "--frames", "24", "--out",
                                       (scratch / "f_%02d.png").string()}, nullptr);
    if (one > 0 && sequence > 0) figures.push_back({"render.seconds_per_frame.bubble.1280x720", (sequence - one) / 23.0, "s", 1});
    std::filesystem::remove_all(scratch);
    return figures;
}

} // namespace

double medianOf(int warmup, int runs, const std::function<double()>& sample) {
    for (int i = 0; i < warmup; ++i) sample();
    std::vector<double> values(runs);
    for (auto& v : values) v = sample();
    std::sort(values.begin(), values.end());
    return values.size() % 2 ? values[values.size() / 2]
                             : 0.5 * (values[values.size() / 2 - 1] + values[values.size() / 2]);
}

std::vector<BenchGroup> allBenchmarks() {
    return {{{"vk.empty_dispatch_us", "vk.submit_wait_us", "vk.readback_1280x720_ms"}, deviceCosts},
            {{"film.lut_bake_ms"}, filmTables},
            {{"mesh.build_ms.10k_faces"}, meshBuild},
            {{"simulate.steps_per_s.cube.64", "simulate.steps_per_s.cube.64.cpu_reference", "simulate.gpu_memory_mb.cube.64"},
             simulateRates},
            {{"simulate.steps_per_s.bubble.32", "simulate.steps_per_s.bubble.32.start_up", "simulate.steps_per_s.bubble.32.cpu_reference", "simulate.steps_per_s.bubble.32.stam"},
             bubbleRates},
            {{"view.fps.bubble.1280x720", "view.fps.bubble.1280x720.step_ms", "view.fps.bubble.1280x720.frame_ms",
              "view.fps.bubble.1280x720.framed"},
             bubbleViewRate},
            {{"simulate.steps_per_s.bubble.32.deforming", "simulate.reshape_ms.bubble.32.deforming", "view.fps.bubble.1280x720.deforming"},
             deformingRates},
            {{"simulate.steps_per_s.torus2048.16", "simulate.steps_per_s.torus2048.16.cpu_reference"}, manyPatchRates},
            {{"export.seconds_per_frame.bubble.64", "render.seconds_per_frame.bubble.64", "export.frame_cost_vs_render.bubble.64"},
             exportCosts},
            {{"render.frame_ms.cube.1280x720", "render.frame_ms.cube.1280x720.samples_1", "view.fps.cube.960x540", "view.fps.burst.960x540", "render.peak_rss_mb",
              "render.seconds_per_frame.bubble.1280x720"}, renderCosts}};
}

int runBench(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kBenchSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kBenchSpec).c_str(), stdout);
        return kExitOk;
    }
    const std::string prefix = args.getOr("--filter", "");
    if (args.has("--filter") && prefix.empty())
        throw UsageError("--filter: the prefix is empty (leave --filter out to run every benchmark)");
    const bool json = args.has("--json");
    const auto context = std::make_shared<vk::Context>(contextOptions(args));

    std::vector<BenchGroup> groups = allBenchmarks();
    std::vector<BenchFigure> figures;
    for (const auto& group : groups) {
        const bool wanted = std::any_of(group.names.begin(), group.names.end(),
                                        [&](const std::string& n) { return n.rfind(prefix, 0) == 0; });
        if (!wanted) continue;
        for (auto& figure : group.run(context))
            if (figure.name.rfind(prefix, 0) == 0) figures.push_back(figure);
    }
    requireNoValidationErrors(*context);
    if (figures.empty()) throw UsageError("--filter: no benchmark figure starts with '" + prefix + "'");

    const std::string device = context->properties().deviceName;
    if (json) {
        nlohmann::json out = nlohmann::json::array();
        for (const auto& f : figures)
            out.push_back({{"name", f.name}, {"value", f.value}, {"unit", f.unit}, {"runs", f.runs}, {"device", device}});
        std::printf("%s\n", out.dump(2).c_str());
    } else {
        std::printf("device: %s\n%-44s %14s  %-6s %s\n", device.c_str(), "figure", "median", "unit", "runs");
        for (const auto& f : figures)
            std::printf("%-44s %14.4g  %-6s %d\n", f.name.c_str(), f.value, f.unit.c_str(), f.runs);
    }
    return kExitOk;
}

} // namespace bubble
