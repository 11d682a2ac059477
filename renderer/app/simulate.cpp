// `bubble simulate`: the surface flow headless, with statistics and checkpoints.
#include "app/commands.h"
#include "film/film_lut.h"
#include "fluid/cpu_solver.h"
#include "fluid/gpu_solver.h"
#include "base/atomic_file.h"
#include "scene/input_error.h"
#include "app/scene_setup.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace bubble {

namespace {

const CommandSpec kSimulateSpec{
    "simulate",
    "[SCENE] --steps N [options]",
    "Run the surface flow headless on SCENE (default scenes/cube.gltf) and report statistics.\n"
    "The same seed gives the same state after N steps, straight through or resumed from a checkpoint.",
    {
        {"--steps", "N", "time steps to run (required)"},
        {"--resolution", "N", "cells per patch side, even, 16-512 (default 64)"},
        {"--dt", "S", "time step, seconds (default 1/60)"},
        {"--seed", "S", "seed of the initial thickness noise (default 1)"},
        {"--stats", "FILE.json", "write the statistics as JSON (also printed)"},
        {"--gravity", "G", "gravity, scene units/s^2 (default 1)"},
        {"--drainage", "D", "h^3 drainage rate (default 0.02; 0 turns it off)"},
        {"--evaporation", "E", "evaporation, nm/s (default 0)"},
        {"--viscosity", "V", "kinematic viscosity, scene units^2/s (default 2e-4)"},
        {"--residual", "R", "relative residual of the pressure solve (default 1e-3)"},
        {"--maccormack", "", "MacCormack advection with a limiter (sharper bands)"},
        {"--seed-faithful", "", "thickness as a passive density (no drainage, no buoyancy), as the seed paper"},
        {"--save-state", "FILE", "write a checkpoint after the last step"},
        {"--load-state", "FILE", "resume from a checkpoint"},
        {"--cpu", "", "run the CPU reference instead of the GPU"},
        allowOutsideUrisOption(),
        maxMemoryOption(),
    },
    1};

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

} // namespace

FluidParams fluidParamsFromArgs(const ParsedArgs& args, FluidParams p) {
    p.resolution = uint32_t(args.setting("resolution", p.resolution));
    p.dt = args.setting("dt", p.dt);
    p.seed = uint64_t(args.setting("seed", double(p.seed)));
    p.gravity = args.setting("gravity", p.gravity);
    p.drainage = args.setting("drainage", p.drainage);
    p.evaporation = args.setting("evaporation", p.evaporation);
    p.viscosity = args.setting("viscosity", p.viscosity);
    p.residual = args.setting("residual", p.residual);
    if (args.has("--seed-faithful")) p.seed_faithful = true;
    if (args.has("--maccormack")) p.maccormack = true;
    return p;
}

int runSimulate(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kSimulateSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kSimulateSpec).c_str(), stdout);
        return kExitOk;
    }
    if (!args.has("--steps")) throw UsageError("--steps N is required");
    const long steps = args.integer("--steps", 0, 0, 100000000);
    if (auto stats = args.get("--stats")) checkOutputPath("--stats", *stats, {".json"});
    if (auto state = args.get("--save-state")) checkOutputPath("--save-state", *state, {});
    const std::string scene = args.positionals().empty() ? std::string(BUBBLE_DEFAULT_SCENE) : args.positionals()[0];
    const SceneFile scene_file = loadSceneWithWarnings(scene, args);
    const FluidParams params = fluidParamsFromArgs(args, scene_file.settings.fluid);

    const SubdivisionSurface surface = buildSubdivisionSurface(scene_file.soup, scene);
    MemoryEstimate{0, uint64_t(surface.limit.patchCount()) * (params.resolution + 2) * (params.resolution + 2), 0}.check(args);
    const FluidGrid grid = buildFluidGrid(surface, params.resolution);
    const CheckpointInfo info = checkpointInfo(grid, params);
    FluidState start = args.has("--load-state") ? loadFluidState(*args.get("--load-state"), info)
                                                : initialFluidState(grid, params);

    std::unique_ptr<vk::Context> context;
    std::unique_ptr<FluidSolver> solver;
    GpuFluidSolver* gpu = nullptr;
    if (args.has("--cpu")) {
        solver = std::make_unique<CpuFluidSolver>(grid, params);
    } else {
        context = std::make_unique<vk::Context>(contextOptions(args));
        auto g = std::make_unique<GpuFluidSolver>(*context, grid, params);
        gpu = g.get();
        solver = std::move(g);
    }
    solver->setState(start);
    const double volume_start = filmVolume(grid, start.cells);

    std::vector<double> step_ms;
    double iterations = 0;
    const bool progress = isatty(STDERR_FILENO);
    for (long s = 0; s < steps; ++s) {
        const auto t0 = std::chrono::steady_clock::now();
        const StepReport report = solver->step({});
        const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        step_ms.push_back(gpu ? gpu->lastStepMilliseconds() : wall_ms);
        iterations += report.pressure_cycles;
        if (progress && (s % 10 == 0 || s + 1 == steps)) std::fprintf(stderr, "\rbubble: step %ld/%ld", s + 1, steps);
    }
    if (progress) std::fprintf(stderr, "\n");
    if (context) requireNoValidationErrors(*context);

    const FluidState end = solver->state();
    const double table_max_nm = FilmLutParams{}.max_thickness_nm;
    double hmin = INFINITY, hmax = -INFINITY, hsum = 0, area = 0, area_above_table = 0;
    long nonfinite = 0;
    for (uint32_t p = 0; p < grid.patches; ++p)
        for (int y = 0; y < int(grid.n); ++y)
            for (int x = 0; x < int(grid.n); ++x) {
                const uint32_t i = grid.index(int(p), x, y);
                const glm::vec4 c = end.cells[i];
                for (size_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane)
                    for (int k = 0; k < 4; ++k) nonfinite += !std::isfinite(end.cells[plane * grid.cellCount() + i][k]);
                const double a = grid.cell_pos[i].w;
                hmin = std::min(hmin, double(c.z));
                hmax = std::max(hmax, double(c.z));
                hsum += c.z * a;
                area += a;
                if (c.z > table_max_nm) area_above_table += a;
            }
    const auto [div_before, div_after] = steps > 0 ? solver->divergenceBeforeAfter() : std::pair{0.0, 0.0};
    nlohmann::json stats = {
        {"scene", scene},
        {"solver", gpu ? "gpu" : "cpu"},
        {"device", context ? std::string(context->properties().deviceName) : std::string("cpu reference")},
        {"steps", steps},
        {"steps_total", end.steps},
        {"time_s", end.time},
        {"resolution", grid.n},
        {"patches", grid.patches},
        {"volume_start", volume_start},
        {"volume_end", filmVolume(grid, end.cells)},
        // Surface concentration (mol/m^2) times area (scene units^2), both faces' mean.
        {"surfactant_start", fieldIntegral(grid, start.cells, "surfactant")},
        {"surfactant_end", fieldIntegral(grid, end.cells, "surfactant")},
        {"thickness_min_nm", hmin},
        {"thickness_mean_nm", area > 0 ? hsum / area : 0.0},
        {"thickness_max_nm", hmax},
        {"divergence_max", div_before > 0 ? div_after / div_before : 0.0},
        {"divergence_before_projection", div_before},
        {"divergence_after_projection", div_after},
        {"pressure_cycles_mean", steps > 0 ? iterations / double(steps) : 0.0},
        {"multigrid_levels", grid.levels.size()},
        {"coarse_sweeps", grid.coarse_sweeps},
        {"diffusion_sweeps", diffusionWeights(grid, params).size()},
        {"nonfinite", nonfinite},
        {"thickness_above_table_fraction", area > 0 ? area_above_table / area : 0.0},
        {"ms_per_step_median", median(step_ms)},
        {"gpu_memory_bytes", gpu ? gpu->gpuBytes() : size_t(0)},
    };
    if (area_above_table > 0)
        std::fprintf(stderr, "bubble: warning: %.1f%% of the film is thicker than the colour table's %.0f nm (drawn with its last colour)\n",
                     100 * area_above_table / area, table_max_nm);
    if (auto path = args.get("--stats")) writeFileAtomically(*path, stats.dump(2) + "\n");
    if (auto path = args.get("--save-state")) {
        if (nonfinite == 0) saveFluidState(*path, end, info);
    }
    std::printf("%s\n", stats.dump(2).c_str());
    if (nonfinite) throw std::runtime_error(std::to_string(nonfinite) + " non-finite values in the flow (no checkpoint written)");
    return kExitOk;
}

} // namespace bubble
