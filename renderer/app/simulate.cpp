// `bubble simulate`: the surface flow headless, with statistics and checkpoints.
#include "app/commands.h"
#include "app/output_files.h"
#include "film/film_lut.h"
#include "fluid/cpu_solver.h"
#include "fluid/flow_bounds.h"
#include "fluid/gpu_solver.h"
#include "base/atomic_file.h"
#include "scene/input_error.h"
#include "scene/setting_ranges.h"
#include "app/scene_setup.h"
#include "fluid/state_fields.h"
#include "render/trace_plot.h"
#include "burst/cpu_burst.h"
#include "burst/film_burst.h"
#include "burst/gpu_burst.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

namespace bubble {

namespace {

const CommandSpec kSimulateSpec{
    "simulate",
    "[SCENE] --steps N [options]",
    "Run the surface flow headless on SCENE (default scenes/cube.gltf) and report statistics.\n"
    "The same seed gives the same state after N steps, straight through or resumed from a checkpoint.",
    withOptions(withOptions(physicsOptions(), burstOptions()), {
        {"--steps", "N", "time steps to run (required)"},
        {"--resolution", "N", "cells per patch side, even, 16-512 (default 64)"},
        {"--stats", "FILE.json", "write the statistics as JSON (also printed)"},
        {"--trace", "FILE.csv", "a row of figures every --trace-every steps"},
        {"--trace-every", "K", "steps between trace rows (default 10)"},
        {"--trace-plot", "FILE.png", "the trace's curves, plotted"},
        {"--dump-cells", "FILE.csv", "every interior cell at the end: position, area, thickness, surfactant, velocity (SI), burst arrival time"},
        {"--save-state", "FILE", "write a checkpoint after the last step"},
        {"--load-state", "FILE", "resume from a checkpoint"},
        {"--save-state-every", "K", "a checkpoint every K frames of a shot, to --state-pattern: what `render --frame-range` resumes from"},
        {"--state-pattern", "PATTERN", "checkpoint files, %d the frame number; frame f is the flow after --prewarm + f x --steps-per-frame steps"},
        {"--steps-per-frame", "K", "the shot's flow steps between frames (default 1)"},
        {"--fps", "F", "the shot's frames per simulated second instead: the steps between frames follow from --dt"},
        {"--prewarm", "K", "the shot's flow steps before its first frame (default 30)"},
        {"--first-number", "N", "the shot's first frame number (default 0)"},
        {"--cpu", "", "run the CPU reference instead of the GPU"},
        {"--pass-timings", "", "GPU time per pass, in the stats (`gpu_passes`) and on stderr; its timestamps make the steps slower"},
        allowOutsideUrisOption(),
        maxMemoryOption(),
    }),
    1};

// --dump-cells: one row per interior cell, SI units, world coordinates; the burst's arrival
// time (simulated s) where its front has passed, else empty.
std::string cellTable(const FluidGrid& grid, const FluidParams& params, const FluidState& state, const FilmBurst& burst,
                      const std::vector<glm::vec4>& record) {
    std::string csv = "patch,i,j,x,y,z,area_m2,thickness_nm,surfactant,ux,uy,uz,arrival_time_s\n";
    const double s = params.metres_per_unit, inv_cells = 1.0 / (double(grid.n) * grid.n);
    const StateSlot g = stateSlot(stateField("surfactant"));
    char row[384];
    forEachInterior(grid, [&](int p, int x, int y, int index) {
        const size_t i = size_t(index);
        const glm::vec4 c = state.cells[i], at = grid.cell_pos[i];
        const glm::dvec3 u = worldVelocity(grid, params, uint32_t(i), c);
        std::snprintf(row, sizeof row, "%d,%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,", p, x, y, at.x * s, at.y * s, at.z * s,
                      at.w * inv_cells * s * s, c.z, state.cells[g.plane * grid.cellCount() + i][int(g.lane)], u.x, u.y, u.z);
        csv += row;
        if (record[i].w != 0.0f) {
            std::snprintf(row, sizeof row, "%.9g", burst.clock().startTime() + record[i].x);
            csv += row;
        }
        csv += "\n";
    });
    return csv;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

} // namespace

FluidParams fluidParamsFromArgs(const ParsedArgs& args, FluidParams p) {
    p = physicsFromArgs(args, p);
    p.resolution = uint32_t(args.setting("resolution", p.resolution));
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
    if (args.has("--pass-timings") && args.has("--cpu")) throw UsageError("--pass-timings times the GPU's passes: not with --cpu");
    const std::string scene = args.positionals().empty() ? std::string(BUBBLE_DEFAULT_SCENE) : args.positionals()[0];
    OutputFiles files;
    files.input("the scene", scene);
    files.input("--load-state", args.getOr("--load-state", ""), "--state-pattern");
    if (auto stats = args.get("--stats")) files.output("--stats", *stats, {".json"});
    if (auto state = args.get("--save-state")) files.output("--save-state", *state, {});
    if (auto trace = args.get("--trace")) files.output("--trace", *trace, {".csv"});
    if (auto plot = args.get("--trace-plot")) files.output("--trace-plot", *plot, {".png"});
    if (auto cells = args.get("--dump-cells")) files.output("--dump-cells", *cells, {".csv"});
    const long trace_every = args.integer("--trace-every", 10, 1, 100000000);
    // Checkpoints of a shot's frames, numbered and spaced as `render --save-state-every` writes them.
    const long save_every = args.integer("--save-state-every", 0, 1, 100000000);
    const auto state_pattern = args.get("--state-pattern");
    if (save_every > 0 && !state_pattern) throw UsageError("--save-state-every: needs --state-pattern PATTERN");
    if (state_pattern && save_every == 0) throw UsageError("--state-pattern: needs --save-state-every K");
    FrameSequence shot = frameSequence(args);
    if (state_pattern) // the frames a run may reach: any number from the first on
        files.pattern("--state-pattern", *state_pattern, shot.first_number, std::numeric_limits<int>::max() - long(shot.first_number), {});
    const SceneFile scene_file = loadSceneWithWarnings(scene, args);
    const FluidParams params = fluidParamsFromArgs(args, scene_file.settings.fluid);
    const BurstParams burst_params = burstFromArgs(args, scene_file.settings.burst);
    shot.followFps(params.dt);
    if (save_every > 0 && shot.steps_per_frame == 0) throw UsageError("--save-state-every: needs --steps-per-frame of 1 or more");

    const SubdivisionSurface surface = buildSubdivisionSurface(scene_file.soup, scene);
    MemoryEstimate{0, uint64_t(surface.limit.patchCount()) * (params.resolution + 2) * (params.resolution + 2), 0}.check(args);
    const FluidGrid grid = buildFluidGrid(surface, params.resolution);
    const CheckpointInfo info = checkpointInfo(grid, params);
    CheckpointInfo frame_info = info; // the shot's frames record its timing, and resume only it
    if (save_every > 0) frame_info.shot = shot.timing();
    FluidState start = args.has("--load-state") ? loadFluidState(*args.get("--load-state"), frame_info)
                                                : initialFluidState(grid, params);
    for (const char* initial : {"--thickness-nm", "--uniform-surfactant"}) // what the initial film is, which a resume does not make
        if (args.has("--load-state") && args.has(initial))
            std::fprintf(stderr, "bubble: warning: %s sets the initial film: the checkpoint's film wins (--load-state)\n", initial);

    std::unique_ptr<vk::Context> context;
    std::unique_ptr<FluidSolver> solver;
    GpuFluidSolver* gpu = nullptr;
    if (args.has("--cpu")) {
        solver = std::make_unique<CpuFluidSolver>(grid, params);
    } else {
        context = std::make_unique<vk::Context>(contextOptions(args));
        auto g = std::make_unique<GpuFluidSolver>(*context, grid, params);
        gpu = g.get();
        gpu->setProfiling(args.has("--pass-timings"));
        solver = std::move(g);
    }
    solver->setState(start);
    // The burst reads the film where the solver keeps it: the GPU's current state buffer, or a
    // host copy of the reference's state.
    std::vector<glm::vec4> host_film = start.cells;
    std::unique_ptr<BurstEngine> burst_engine;
    GpuBurstEngine* gpu_burst = nullptr;
    if (gpu) {
        auto engine = std::make_unique<GpuBurstEngine>(*context, grid);
        gpu_burst = engine.get();
        burst_engine = std::move(engine);
    } else {
        burst_engine = std::make_unique<CpuBurstEngine>(grid, host_film);
    }
    FilmBurst burst(grid, params, burst_params, *burst_engine);
    const FilmBurst::FilmCells film_cells = [&] { return solver->state().cells; };
    const double table_max_nm = FilmLutParams{}.max_thickness_nm;
    const FilmFigures first = filmFigures(grid, params, start.cells);
    FlowGuard guard(grid, params, first);

    // The trace: a row before the first step and every trace_every steps after it.
    const bool tracing = args.has("--trace") || args.has("--trace-plot");
    std::string trace_csv = "step,time_s,volume,surfactant,kinetic_energy,thickness_min_nm,thickness_mean_nm,thickness_max_nm,"
                            "pressure_cycles,burst_area_fraction,burst_time_s,thickness_gradient_nm_per_mm,enstrophy\n";
    std::vector<double> trace_time;
    std::vector<std::vector<double>> trace_columns(10); // the row's figures after the time
    auto traceRow = [&](long step, const FluidState& state, int cycles) {
        const std::vector<glm::vec4> record = burst_engine->record();
        const FilmFigures f = filmFigures(grid, params, state.cells, INFINITY, &record);
        guard.check(f, state.steps);
        const FilmPattern pattern = filmPattern(grid, params, state.cells, &record);
        const BurstFigures b = burstFigures(grid, params, burst.clock(), record, state.cells);
        const double row[] = {burst.time(state.time), f.volume_m3, f.surfactant_mol, f.kinetic_energy_j, f.thickness_min_nm,
                              f.thickness_mean_nm, f.thickness_max_nm, double(cycles), b.area_fraction,
                              pattern.thickness_gradient_nm_per_mm, pattern.enstrophy_m2_per_s2};
        char text[512];
        std::snprintf(text, sizeof text, "%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,", step, row[0], row[1], row[2], row[3],
                      row[4], row[5], row[6], cycles, row[8]);
        trace_csv += text;
        if (b.gone_time_s) {
            std::snprintf(text, sizeof text, "%.9g", *b.gone_time_s);
            trace_csv += text;
        }
        std::snprintf(text, sizeof text, ",%.9g,%.9g\n", row[9], row[10]);
        trace_csv += text;
        trace_time.push_back(row[0]);
        for (size_t c = 0; c < trace_columns.size(); ++c) trace_columns[c].push_back(row[c + 1]);
    };
    if (tracing) traceRow(0, start, 0);

    std::vector<double> step_ms;
    double iterations = 0;
    const bool progress = isatty(STDERR_FILENO);
    long flow_steps = 0, capped_steps = 0; // capped: the solve stopped at its V-cycle cap short of --residual
    // After the shot's step `total` (its prewarm included): its frame's checkpoint, if it is
    // one to write (not while the film bursts: checkpoints hold no burst).
    long checkpoints = 0;
    auto saveFrameState = [&](uint64_t total) {
        if (save_every == 0 || burst.started() || total < uint64_t(shot.prewarm)) return;
        const uint64_t since = total - uint64_t(shot.prewarm);
        if (since % uint64_t(shot.steps_per_frame) != 0 || (since / uint64_t(shot.steps_per_frame)) % uint64_t(save_every) != 0)
            return;
        const long frame = long(since / uint64_t(shot.steps_per_frame)) + shot.first_number;
        if (frame > std::numeric_limits<int>::max()) return;
        saveFluidState(framePath(*state_pattern, int(frame)), solver->state(), frame_info);
        ++checkpoints;
    };
    if (!args.has("--load-state")) saveFrameState(start.steps); // a resumed state is already written
    for (long s = 0; s < steps; ++s) {
        StepReport report;
        if (burst.started()) {
            burst.advance(params.dt); // the flow stands still while the film bursts
        } else {
            const auto t0 = std::chrono::steady_clock::now();
            report = solver->step({});
            const double wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            step_ms.push_back(gpu ? gpu->lastStepMilliseconds() : wall_ms);
            iterations += report.pressure_cycles;
            if (report.pressure_cycles >= params.max_pressure_cycles && report.residual > params.residual) ++capped_steps;
            ++flow_steps;
            if (gpu_burst) gpu_burst->setFilm(gpu->currentState());
            else host_film = solver->state().cells;
            burst.afterFlowStep(start.time + double(flow_steps) * params.dt, film_cells);
            guard.afterStep(*solver, report, start.steps + uint64_t(flow_steps), burst.started()); // a diverged film "ruptures"
            saveFrameState(start.steps + uint64_t(flow_steps));
        }
        if (tracing && ((s + 1) % trace_every == 0 || s + 1 == steps)) traceRow(s + 1, solver->state(), report.pressure_cycles);
        if (progress && (s % 10 == 0 || s + 1 == steps)) std::fprintf(stderr, "\rbubble: step %ld/%ld", s + 1, steps);
    }
    if (progress) std::fprintf(stderr, "\n");
    if (context) requireNoValidationErrors(*context);

    const FluidState end = solver->state();
    const std::vector<glm::vec4> burst_record = burst_engine->record();
    const FilmFigures last = filmFigures(grid, params, end.cells, table_max_nm, &burst_record);
    const FilmPattern last_pattern = filmPattern(grid, params, end.cells, &burst_record);
    guard.check(last, end.steps); // before any figure is reported or written
    const auto [div_before, div_after] = flow_steps > 0 ? solver->divergenceBeforeAfter() : std::pair{0.0, 0.0};
    const BurstFigures burst_end = burstFigures(grid, params, burst.clock(), burst_record, end.cells);
    nlohmann::json stats = runRecord(scene, params, grid.extent * params.metres_per_unit);
    stats.update({
        {"scene", scene},
        {"model", filmModelName(params.model)},
        {"solver", gpu ? "gpu" : "cpu"},
        {"device", context ? std::string(context->properties().deviceName) : std::string("cpu reference")},
        {"steps", steps},
        {"steps_total", end.steps},
        {"time_s", burst.time(end.time)},
        {"dt_s", params.dt},
        {"resolution", grid.n},
        {"patches", grid.patches},
        {"metres_per_unit", params.metres_per_unit},
        // SI: m^3 of liquid, mol of surfactant on one face.
        {"volume_start", first.volume_m3},
        {"volume_end", last.volume_m3},
        {"surfactant_start", first.surfactant_mol},
        {"surfactant_end", last.surfactant_mol},
        {"kinetic_energy", last.kinetic_energy_j},
        {"thickness_min_nm", last.thickness_min_nm},
        {"thickness_mean_nm", last.thickness_mean_nm},
        {"thickness_max_nm", last.thickness_max_nm},
        {"thickness_below_rupture_fraction", last.below_rupture_fraction},
        {"thickness_above_table_fraction", last.above_nm_fraction},
        {"thickness_gradient_nm_per_mm", last_pattern.thickness_gradient_nm_per_mm},
        {"enstrophy", last_pattern.enstrophy_m2_per_s2}, // m^2/s^2: the vorticity squared over the film's area
        {"rupture_nm", params.rupture_nm},
        // The burst: when it began (null: it did not), the surface its front has swept, when
        // the film was gone (null: not yet), and the liquid its rim holds.
        {"burst_start_s", burst.started() ? nlohmann::json(burst.clock().startTime()) : nlohmann::json()},
        {"burst_area_fraction", burst_end.area_fraction},
        {"burst_time_s", burst_end.gone_time_s ? nlohmann::json(*burst_end.gone_time_s) : nlohmann::json()},
        {"burst_film_volume", burst_end.film_volume_m3},
        {"burst_rim_volume", burst_end.rim_volume_m3},
        {"burst_sub_step_s", burst.clock().subStep()},
        {"divergence_max", div_before > 0 ? div_after / div_before : 0.0},
        {"divergence_before_projection", div_before},
        {"divergence_after_projection", div_after},
        {"pressure_cycles_mean", flow_steps > 0 ? iterations / double(flow_steps) : 0.0},
        {"pressure_cap_steps", capped_steps},
        {"multigrid_levels", grid.levels.size()},
        {"coarse_sweeps", grid.coarse_sweeps},
        {"diffusion_sweeps", diffusionWeights(grid, params).size()},
        {"diffusion_radius", diffusionRadius(grid, params)},
        {"nonfinite", last.nonfinite},
        {"ms_per_step_median", median(step_ms)},
        {"gpu_memory_bytes", gpu ? gpu->gpuBytes() : size_t(0)},
        {"checkpoints_written", checkpoints}, // --save-state-every
    });
    if (gpu && args.has("--pass-timings")) {
        const double steps_profiled = double(std::max<uint64_t>(gpu->profiledSteps(), 1));
        nlohmann::json passes = nlohmann::json::array();
        std::fprintf(stderr, "%-40s %5s %10s %11s\n", "pass", "level", "ms/step", "dispatches");
        for (const GpuFluidSolver::PassTime& t : gpu->passTimes()) {
            passes.push_back({{"pass", t.pass}, {"level", t.level}, {"ms_per_step", t.milliseconds / steps_profiled},
                              {"dispatches_per_step", double(t.dispatches) / steps_profiled}});
            std::fprintf(stderr, "%-40s %5s %10.3f %11.2f\n", t.pass.c_str(), t.level < 0 ? "" : std::to_string(t.level).c_str(),
                         t.milliseconds / steps_profiled, double(t.dispatches) / steps_profiled);
        }
        stats["gpu_passes"] = passes;
    }
    if (capped_steps > 0)
        std::fprintf(stderr, "bubble: warning: the pressure solve stopped at its cap of %d V-cycles short of --residual %s on %ld of %ld "
                             "steps (pressure_cap_steps)\n",
                     params.max_pressure_cycles, settingNumber(params.residual).c_str(), capped_steps, flow_steps);
    if (last.above_nm_fraction > 0)
        std::fprintf(stderr, "bubble: warning: %.1f%% of the film is thicker than the colour table's %.0f nm (drawn with its last colour)\n",
                     100 * last.above_nm_fraction, table_max_nm);
    if (auto path = args.get("--stats")) writeFileAtomically(*path, stats.dump(2) + "\n");
    if (auto path = args.get("--trace")) writeFileAtomically(*path, trace_csv);
    if (auto path = args.get("--trace-plot"))
        writeTracePlot(*path, trace_time,
                       {{"film thickness (nm)", {"min", "mean", "max"}, {trace_columns[3], trace_columns[4], trace_columns[5]}},
                        {"kinetic energy (J)", {"kinetic energy"}, {trace_columns[2]}},
                        {"thickness gradient (nm/mm)", {"mean"}, {trace_columns[8]}},
                        {"enstrophy (m^2/s^2)", {"enstrophy"}, {trace_columns[9]}},
                        {"volume (m^3)", {"film volume"}, {trace_columns[0]}},
                        {"surfactant (mol)", {"surfactant"}, {trace_columns[1]}},
                        {"multigrid V-cycles per step", {"cycles"}, {trace_columns[6]}},
                        {"burst: area swept", {"fraction"}, {trace_columns[7]}}});
    if (auto path = args.get("--dump-cells")) writeFileAtomically(*path, cellTable(grid, params, end, burst, burst_record));
    if (auto path = args.get("--save-state")) {
        if (burst.started())
            std::fprintf(stderr, "bubble: warning: --save-state: the checkpoint holds the film as it was when it burst (at %.6g s); "
                                 "the burst itself is not saved\n", burst.clock().startTime());
        saveFluidState(*path, end, info);
    }
    std::printf("%s\n", stats.dump(2).c_str());
    return kExitOk;
}

} // namespace bubble
