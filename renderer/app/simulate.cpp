// `bubble simulate`: the surface flow headless, with statistics and checkpoints.
#include "app/commands.h"
#include "app/output_files.h"
#include "app/scene_setup.h"
#include "base/atomic_file.h"
#include "film/film_lut.h"
#include "fluid/gpu_solver.h"
#include "render/trace_plot.h"
#include "scene/setting_ranges.h"
#include "simulation/simulation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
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

} // namespace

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
    SimulationSettings settings = simulationSettings(args, scene);
    Simulation sim(std::move(settings));
    const FluidParams& params = sim.params();
    shot.followFps(params.dt);
    if (save_every > 0 && shot.steps_per_frame == 0) throw UsageError("--save-state-every: needs --steps-per-frame of 1 or more");
    const CheckpointInfo info = sim.checkpointInfo();
    CheckpointInfo frame_info = info; // the shot's frames record its timing, and resume only it
    if (save_every > 0) frame_info.shot = shot.timing();
    if (auto path = args.get("--load-state")) sim.loadState(*path, frame_info);
    for (const char* initial : {"--thickness-nm", "--uniform-surfactant"}) // what the initial film is, which a resume does not make
        if (args.has("--load-state") && args.has(initial))
            std::fprintf(stderr, "bubble: warning: %s sets the initial film: the checkpoint's film wins (--load-state)\n", initial);
    if (GpuFluidSolver* gpu = sim.gpuSolver()) gpu->setProfiling(args.has("--pass-timings"));

    // The trace: a row before the first step and every trace_every steps after it.
    const bool tracing = args.has("--trace") || args.has("--trace-plot");
    std::string trace_csv = "step,time_s,volume,surfactant,kinetic_energy,thickness_min_nm,thickness_mean_nm,thickness_max_nm,"
                            "pressure_cycles,burst_area_fraction,burst_time_s,thickness_gradient_nm_per_mm,enstrophy,area_m2,extent_x_m,"
                            "extent_y_m,extent_z_m";
    // A scene of several films: each film's own figures after the totals.
    const size_t trace_films = sim.films().size() > 1 ? sim.films().size() : 0;
    for (size_t k = 0; k < trace_films; ++k)
        for (const char* column : {"volume", "surfactant", "thickness_mean_nm", "burst_area_fraction"})
            trace_csv += ",film" + std::to_string(k) + "_" + column;
    trace_csv += "\n";
    std::vector<double> trace_time;
    std::vector<std::vector<double>> trace_columns(14); // the row's figures after the time
    auto traceRow = [&](long step, int cycles) {
        const Simulation::Figures figures = sim.figures();
        const FilmFigures& f = figures.film;
        const double row[] = {figures.time_s, f.volume_m3, f.surfactant_mol, f.kinetic_energy_j, f.thickness_min_nm,
                              f.thickness_mean_nm, f.thickness_max_nm, double(cycles), figures.burst.area_fraction,
                              figures.pattern.thickness_gradient_nm_per_mm, figures.pattern.enstrophy_m2_per_s2, figures.area_m2,
                              figures.extent_m.x, figures.extent_m.y, figures.extent_m.z};
        char text[512];
        std::snprintf(text, sizeof text, "%ld,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.9g,", step, row[0], row[1], row[2], row[3],
                      row[4], row[5], row[6], cycles, row[8]);
        trace_csv += text;
        if (figures.burst.gone_time_s) {
            std::snprintf(text, sizeof text, "%.9g", *figures.burst.gone_time_s);
            trace_csv += text;
        }
        std::snprintf(text, sizeof text, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", row[9], row[10], row[11], row[12], row[13], row[14]);
        trace_csv += text;
        for (size_t k = 0; k < trace_films; ++k) {
            std::snprintf(text, sizeof text, ",%.9g,%.9g,%.9g,%.9g", figures.films[k].volume_m3, figures.films[k].surfactant_mol,
                          figures.films[k].thickness_mean_nm, figures.film_bursts[k].area_fraction);
            trace_csv += text;
        }
        trace_csv += "\n";
        trace_time.push_back(row[0]);
        for (size_t c = 0; c < trace_columns.size(); ++c) trace_columns[c].push_back(row[c + 1]);
    };
    if (tracing) traceRow(0, 0);

    const bool progress = isatty(STDERR_FILENO);
    // After the shot's step `total` (its prewarm included): its frame's checkpoint, if it is
    // one to write (not while the film bursts: checkpoints hold no burst).
    long checkpoints = 0;
    auto saveFrameState = [&](uint64_t total) {
        if (save_every == 0 || sim.bursting() || total < uint64_t(shot.prewarm)) return;
        const uint64_t since = total - uint64_t(shot.prewarm);
        if (since % uint64_t(shot.steps_per_frame) != 0 || (since / uint64_t(shot.steps_per_frame)) % uint64_t(save_every) != 0)
            return;
        const long frame = long(since / uint64_t(shot.steps_per_frame)) + shot.first_number;
        if (frame > std::numeric_limits<int>::max()) return;
        sim.saveState(framePath(*state_pattern, int(frame)), frame_info);
        ++checkpoints;
    };
    if (!args.has("--load-state")) saveFrameState(sim.totalSteps()); // a resumed state is already written
    for (long s = 0; s < steps; ++s) {
        const bool flowing = !sim.bursting();
        const StepReport report = sim.step(1);
        if (flowing) saveFrameState(sim.totalSteps());
        if (tracing && ((s + 1) % trace_every == 0 || s + 1 == steps)) traceRow(s + 1, report.pressure_cycles);
        if (progress && (s % 10 == 0 || s + 1 == steps)) std::fprintf(stderr, "\rbubble: step %ld/%ld", s + 1, steps);
    }
    if (progress) std::fprintf(stderr, "\n");
    if (vk::Context* context = sim.context()) requireNoValidationErrors(*context);

    nlohmann::json stats = sim.stats();
    stats["checkpoints_written"] = checkpoints; // --save-state-every
    GpuFluidSolver* gpu = sim.gpuSolver();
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
    const long capped_steps = stats["pressure_cap_steps"];
    if (capped_steps > 0)
        std::fprintf(stderr, "bubble: warning: the pressure solve stopped at its cap of %d V-cycles short of --residual %s on %ld of %ld "
                             "steps (pressure_cap_steps)\n",
                     params.max_pressure_cycles, settingNumber(params.residual).c_str(), capped_steps, long(sim.flowSteps()));
    const double above_table = stats["thickness_above_table_fraction"];
    if (above_table > 0)
        std::fprintf(stderr, "bubble: warning: %.1f%% of the film is thicker than the colour table's %.0f nm (drawn with its last colour)\n",
                     100 * above_table, FilmLutParams{}.max_thickness_nm);
    if (auto path = args.get("--stats")) writeFileAtomically(*path, stats.dump(2) + "\n");
    if (auto path = args.get("--trace")) writeFileAtomically(*path, trace_csv);
    if (auto path = args.get("--trace-plot")) {
        std::vector<TraceSeries> panels = {
            {"film thickness (nm)", {"min", "mean", "max"}, {trace_columns[3], trace_columns[4], trace_columns[5]}},
            {"kinetic energy (J)", {"kinetic energy"}, {trace_columns[2]}},
            {"thickness gradient (nm/mm)", {"mean"}, {trace_columns[8]}},
            {"enstrophy (m^2/s^2)", {"enstrophy"}, {trace_columns[9]}},
            {"volume (m^3)", {"film volume"}, {trace_columns[0]}},
            {"surfactant (mol)", {"surfactant"}, {trace_columns[1]}},
            {"multigrid V-cycles per step", {"cycles"}, {trace_columns[6]}},
            {"burst: area swept", {"fraction"}, {trace_columns[7]}}};
        if (sim.grid().moving) { // the surface's own motion
            panels.push_back({"surface area (m^2)", {"area"}, {trace_columns[10]}});
            panels.push_back({"film's extent (m)", {"x", "y", "z"}, {trace_columns[11], trace_columns[12], trace_columns[13]}});
        }
        writeTracePlot(*path, trace_time, panels);
    }
    if (auto path = args.get("--dump-cells")) writeFileAtomically(*path, sim.cellTable());
    if (auto path = args.get("--save-state")) {
        if (sim.bursting())
            std::fprintf(stderr, "bubble: warning: --save-state: the checkpoint holds the film as it was when it burst (at %.6g s); "
                                 "the burst itself is not saved\n", *sim.burstStart());
        sim.saveState(*path, info);
    }
    std::printf("%s\n", stats.dump(2).c_str());
    return kExitOk;
}

} // namespace bubble
