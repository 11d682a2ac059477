// The surface flow on lavapipe against the CPU reference (same scheme, same kernel code):
// pass by pass, and a chain of full steps.
#include "support/gpu_fixture.h"

#include "fluid/cpu_solver.h"
#include "fluid/gpu_solver.h"
#include "fluid/state_fields.h"
#include "scene/gltf_writer.h"

#include <cmath>
#include <cstring>
#include <cstdio>
#include <map>
#include <tuple>
#include <string>
#include <vector>

namespace bubble {
namespace {

using testing::GpuTest;

// Max |a - b| over interior cells per field of the table (state_fields.h), relative to the
// field's largest magnitude.
struct Difference {
    double velocity = 0, thickness = 0, surfactant = 0;
};

Difference compare(const FluidGrid& g, const FluidState& a, const FluidState& b) {
    std::map<std::string, double> relative;
    for (const StateField& f : kStateFields) {
        double scale = 1e-30, d = 0;
        for (uint32_t c = f.component; c < f.component + f.count; ++c) {
            const size_t plane = c / 4;
            const int lane = int(c % 4);
            for (uint32_t p = 0; p < g.patches; ++p)
                for (int y = 0; y < int(g.n); ++y)
                    for (int x = 0; x < int(g.n); ++x) {
                        const size_t i = plane * g.cellCount() + g.index(int(p), x, y);
                        scale = std::max(scale, double(std::abs(a.cells[i][lane])));
                        d = std::max(d, double(std::abs(a.cells[i][lane] - b.cells[i][lane])));
                    }
        }
        relative[f.name] = d / scale;
    }
    return {relative.at("velocity"), relative.at("thickness"), relative.at("surfactant")};
}

// Every field within `tolerance` of the CPU reference's.
void expectWithin(const Difference& d, double tolerance, const std::string& what = "") {
    EXPECT_LT(d.velocity, tolerance) << what;
    EXPECT_LT(d.thickness, tolerance) << what;
    EXPECT_LT(d.surfactant, tolerance) << what;
}

// Max |a - b| over the grid's ghost cells (every plane, all four components), relative to each
// plane's largest magnitude. (The ghost table's first ghostCount() entries are the grid's; coarser multigrid
// levels follow.)
double ghostDifference(const FluidGrid& g, const FluidState& a, const FluidState& b) {
    double worst = 0;
    for (size_t plane = 0; plane < BUBBLE_STATE_PLANES; ++plane) {
        double scale = 1e-30, d = 0;
        for (size_t k = 0; k < g.ghostCount(); ++k)
            for (int c = 0; c < 4; ++c) {
                const size_t i = plane * g.cellCount() + g.ghosts[k].ghost;
                scale = std::max(scale, double(std::abs(a.cells[i][c])));
                d = std::max(d, double(std::abs(a.cells[i][c] - b.cells[i][c])));
            }
        worst = std::max(worst, d / scale);
    }
    return worst;
}

struct Scene {
    SubdivisionSurface surface;
    FluidGrid grid;
};

Scene load(const char* name, uint32_t n) {
    Scene s{loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/" + name), {}};
    s.grid = buildFluidGrid(s.surface, n);
    return s;
}

StepInput stir() {
    StepInput in;
    in.splats.push_back({glm::vec3(0.8f, 0.3f, 0.2f), 0.4f, glm::vec3(0.0f, 3.0f, -2.0f)});
    return in;
}

// `steps` stirred steps on both solvers, their pressure cycle counts one apart at most (the
// residual check sits on a threshold that fused multiply-add on a GPU may cross a cycle earlier
// or later; lavapipe matches the CPU exactly).
void stepBoth(CpuFluidSolver& cpu, GpuFluidSolver& gpu, int steps, const std::string& what) {
    for (int step = 0; step < steps; ++step) {
        const StepReport rc = cpu.step(stir());
        const StepReport rg = gpu.step(stir());
        EXPECT_NEAR(rc.pressure_cycles, rg.pressure_cycles, 1) << what << ", step " << step;
    }
}

// The Diffuse and Project passes alone from a stirred start (three CPU steps): the GPU's move the
// flow and give the CPU reference's to 1e-5.
void expectPassesMatchCpu(vk::Context& context, const FluidGrid& grid, const FluidParams& params, const std::string& what) {
    CpuFluidSolver cpu(grid, params);
    for (int i = 0; i < 3; ++i) cpu.step(stir());
    const FluidState start = cpu.state();
    for (FluidPass pass : {FluidPass::Diffuse, FluidPass::Project}) {
        CpuFluidSolver reference(grid, params);
        reference.setState(start);
        GpuFluidSolver gpu(context, grid, params);
        gpu.setState(start);
        reference.runPass(pass, stir());
        gpu.runPass(pass, stir());
        const std::string where = what + ", pass " + std::to_string(int(pass));
        EXPECT_GT(compare(grid, start, gpu.state()).velocity, 1e-4) << where;
        expectWithin(compare(grid, reference.state(), gpu.state()), 1e-5, where);
    }
}

TEST_F(GpuTest, FluidChainOfStepsMatchesCpu) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    for (int step = 0; step < 10; ++step) {
        const StepInput in = step < 5 ? stir() : StepInput{};
        const StepReport rc = cpu.step(in);
        const StepReport rg = gpu.step(in);
        const FluidState c = cpu.state(), g = gpu.state();
        const Difference d = compare(s.grid, c, g);
        std::printf("step %d: velocity %.2g thickness %.2g surfactant %.2g (iterations cpu %d gpu %d)\n", step, d.velocity,
                    d.thickness, d.surfactant, rc.pressure_cycles, rg.pressure_cycles);
        // One cycle apart at most: the residual check sits on a threshold that fused multiply-add
        // on a GPU may cross a cycle earlier or later (lavapipe matches the CPU exactly).
        EXPECT_NEAR(rc.pressure_cycles, rg.pressure_cycles, 1);
        EXPECT_LT(ghostDifference(s.grid, c, g), 5e-5); // the ghosts the next step starts from
        // The air flow's cosines of arguments of tens of radians: lavapipe's and the C library's
        // differ by a few units in the last place, which the film's velocity carries.
        expectWithin(d, 5e-5);
    }
}

// Two films on one grid (the cube's first three patches and its last three), each with its own
// thickness range, surfactant and evaporation: the GPU's per-film sums and corrections match the
// CPU's, the film that does not evaporate keeps its volume, the other loses its own.
TEST_F(GpuTest, FilmsKeepTheirOwnTotalsAsCpuDoes) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    FilmOverrides second;
    second.first_patch = s.grid.patches / 2;
    second.thickness_min_nm = 100.0;
    second.thickness_max_nm = 300.0;
    second.surfactant = 3e-7;
    second.evaporation = 100.0;
    params.films = {FilmOverrides{}, second};
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    const FluidState initial = cpu.state();
    const std::vector<double> start = filmVolumes(s.grid, params, initial.cells);
    ASSERT_EQ(start.size(), 2u);
    float thickest[2] = {0, 0}; // each film stretched onto its own range
    forEachInterior(s.grid, [&](int p, int, int, int i) {
        float& t = thickest[uint32_t(p) >= second.first_patch];
        t = std::max(t, initial.cells[size_t(i)].z);
    });
    EXPECT_NEAR(thickest[0], params.thickness_max_nm, 1e-3);
    EXPECT_NEAR(thickest[1], 300.0, 1e-3);
    stepBoth(cpu, gpu, 10, "two films");
    const FluidState c = cpu.state(), g = gpu.state();
    expectWithin(compare(s.grid, c, g), 5e-5, "two films");
    const std::vector<double> cpu_volumes = filmVolumes(s.grid, params, c.cells), gpu_volumes = filmVolumes(s.grid, params, g.cells);
    EXPECT_NEAR(cpu_volumes[0] / start[0], 1.0, 1e-6);
    EXPECT_NEAR(gpu_volumes[0] / start[0], 1.0, 1e-6);
    EXPECT_LT(cpu_volumes[1], 0.95 * start[1]); // 10 steps of 100 nm/s on a 100-300 nm film
    for (size_t f = 0; f < 2; ++f) {
        EXPECT_NEAR(gpu_volumes[f], cpu_volumes[f], 1e-5 * start[f]) << "film " << f;
        EXPECT_NEAR(g.volume_targets[f], c.volume_targets[f], 1e-5 * start[f]) << "film " << f;
        EXPECT_NEAR(g.surfactant_targets[f], c.surfactant_targets[f], 1e-6 * c.surfactant_targets[f]) << "film " << f;
    }
    const std::vector<double> surfactant = fieldIntegrals(s.grid, params, g.cells, "surfactant");
    for (size_t f = 0; f < 2; ++f) EXPECT_NEAR(surfactant[f] / g.surfactant_targets[f], 1.0, 1e-5) << "film " << f;
}

// A splat that stirs one film (the viewer's, under the pointer) moves no cell of the other on
// its first step's forces: the same on both solvers, and not what a splat on every film does.
TEST_F(GpuTest, SplatStirsItsFilmAloneAsCpuDoes) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    params.air_flow = 0; // no other force
    FilmOverrides second;
    second.first_patch = s.grid.patches / 2;
    params.films = {FilmOverrides{}, second};
    auto stepped = [&](int film) {
        StepInput in = stir();
        in.splats[0].film = film;
        CpuFluidSolver cpu(s.grid, params);
        GpuFluidSolver gpu(context(), s.grid, params);
        cpu.step(in);
        gpu.step(in);
        expectWithin(compare(s.grid, cpu.state(), gpu.state()), 5e-5, "splat on film " + std::to_string(film));
        return cpu.state();
    };
    const FluidState one = stepped(1), every = stepped(-1);
    double differ = 0;
    forEachInterior(s.grid, [&](int, int, int, int i) {
        differ = std::max(differ, double(glm::length(glm::vec2(one.cells[size_t(i)]) - glm::vec2(every.cells[size_t(i)]))));
    });
    EXPECT_GT(differ, 1e-6);
}

// Profiling times every dispatch of a step, by pass and level, and leaves the flow as it is.
TEST_F(GpuTest, ProfiledStepsTimeEveryPassAndGiveTheSameFlow) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    GpuFluidSolver plain(context(), s.grid, params), profiled(context(), s.grid, params);
    profiled.setProfiling(true);
    uint64_t cycles = 0;
    for (int step = 0; step < 3; ++step) {
        plain.step(stir());
        cycles += uint64_t(profiled.step(stir()).pressure_cycles);
    }
    const FluidState a = plain.state(), b = profiled.state();
    EXPECT_EQ(a.cells, b.cells);
    EXPECT_EQ(profiled.profiledSteps(), 3u);
    std::map<std::pair<std::string, int>, uint64_t> dispatches;
    auto count = [&](const std::string& pass, int level) { return dispatches[{pass, level}]; };
    double total = 0;
    for (const GpuFluidSolver::PassTime& t : profiled.passTimes()) {
        EXPECT_GE(t.milliseconds, 0.0) << t.pass;
        dispatches[{t.pass, t.level}] = t.dispatches;
        total += t.milliseconds;
    }
    EXPECT_GT(total, 0.0);
    EXPECT_EQ(count("advect", -1), 6u); // MacCormack's: forward and back
    EXPECT_EQ(count("maccormack", -1), 3u);
    EXPECT_EQ(count("diffuse", -1), 3 * diffusionWeights(s.grid, params).size());
    EXPECT_EQ(count("film_operator", 0), 3u);
    EXPECT_EQ(count("subtract_gradient", -1), 3u);
    // Each V-cycle ends in the finest level's measured smoothing (whole: 16 cells a side are one dispatch).
    EXPECT_EQ(count("multigrid_smooth_measured_whole", 0), cycles);
    profiled.setProfiling(false);
    EXPECT_TRUE(profiled.passTimes().empty());
    profiled.step({});
    EXPECT_TRUE(profiled.passTimes().empty());
}

// step() records the V-cycles the last step needed and one more, then the projection's end,
// gated to run once the cycles stop. A solve that needs more (a tight tolerance from a fresh
// film) finds the end not run, goes on a cycle a submission and ends the step then: the flow
// is the CPU's, and the profile counts each pass that ran once.
TEST_F(GpuTest, StepsWhoseSolveOutrunsTheirFirstSubmissionMatchCpu) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    params.residual = 1e-5;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    gpu.setProfiling(true);
    int cycles = 0;
    for (int step = 0; step < 4; ++step) {
        const StepReport rc = cpu.step(stir());
        const StepReport rg = gpu.step(stir());
        // The first step records two cycles: more than that went past its first submission.
        if (step == 0) EXPECT_GT(rg.pressure_cycles, 2);
        EXPECT_NEAR(rc.pressure_cycles, rg.pressure_cycles, 1) << "step " << step;
        expectWithin(compare(s.grid, cpu.state(), gpu.state()), 5e-5, "step " + std::to_string(step));
        cycles += rg.pressure_cycles;
    }
    std::map<std::pair<std::string, int>, uint64_t> dispatches;
    for (const GpuFluidSolver::PassTime& t : gpu.passTimes()) dispatches[{t.pass, t.level}] = t.dispatches;
    EXPECT_EQ((dispatches[{"subtract_gradient", -1}]), 4u);
    EXPECT_EQ((dispatches[{"apply_volume", -1}]), 4u);
    EXPECT_EQ((dispatches[{"multigrid_smooth_measured_whole", 0}]), uint64_t(cycles));
}

// The film operator's coarser levels are kept between the steps that restrict them anew
// (kFilmCoarseInterval); a film that changes fast (a long time step, little surfactant, a hard
// stir) makes them stale within a step, and the V-cycle that finds so has them rebuilt from the
// step's own coefficients before the next. Both solvers decide alike, and the flow stays finite.
TEST_F(GpuTest, StaleCoarseFilmLevelsAreRebuiltWithinTheSolveAsCpuDoes) {
    const Scene s = load("icosahedron.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    params.surfactant = 1e-9;
    params.gravity = 100;
    params.air_flow = 0;
    params.viscosity = 0.01;
    params.dt = 0.1;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    gpu.setProfiling(true);
    StepInput stir;
    stir.splats.push_back({glm::vec3(0.8f, 0.3f, 0.2f), 0.4f, glm::vec3(0.0f, 300.0f, -200.0f)});
    const int steps = 3; // within the interval: only the first restricts them in any case
    for (int step = 0; step < steps; ++step) {
        const StepReport rc = cpu.step(stir), rg = gpu.step(stir);
        EXPECT_EQ(rc.pressure_cycles, rg.pressure_cycles) << "step " << step;
        EXPECT_LT(rg.residual, params.residual) << "step " << step;
        // Past two such steps the two solvers' rounding has grown apart as fast even where
        // every step restricts them (kFilmCoarseInterval 1): the flow is that sensitive.
        if (step < 2) expectWithin(compare(s.grid, cpu.state(), gpu.state()), 5e-5, "step " + std::to_string(step));
    }
    EXPECT_EQ(filmFigures(s.grid, params, gpu.state().cells).nonfinite, 0);
    uint64_t restricted = 0;
    for (const GpuFluidSolver::PassTime& t : gpu.passTimes())
        if (t.pass == "film_restrict" && t.level == 1) restricted = t.dispatches;
    EXPECT_EQ(restricted, uint64_t(steps)); // at the first step, and within the solve of each of the others
}

// Before any step the ghost ring already holds the neighbours' values: a frame drawn at
// step 0 (render --prewarm 0, the viewer after R) shows no patch edges.
TEST_F(GpuTest, FluidGhostsAreFilledBeforeTheFirstStep) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    const FluidState initial = initialFluidState(s.grid, params);
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    const FluidState c = cpu.state(), g = gpu.state();
    size_t filled = 0;
    for (size_t k = 0; k < s.grid.ghostCount(); ++k) filled += c.cells[s.grid.ghosts[k].ghost].z > 0;
    EXPECT_EQ(filled, s.grid.ghostCount()); // every ghost holds film thickness, none the initial zero
    EXPECT_GT(ghostDifference(s.grid, c, initial), 0.1);
    EXPECT_LT(ghostDifference(s.grid, c, g), 1e-6);
}

using PassAndModel = std::tuple<FluidPass, FilmModel>;

std::string passName(const ::testing::TestParamInfo<PassAndModel>& info) {
    static const char* const names[] = {"Ghosts", "Advect", "Diffuse", "Project", "Volume"};
    const FilmModel model = std::get<1>(info.param);
    return std::string(names[int(std::get<0>(info.param))]) + (model == FilmModel::Stam ? "Stam" : "Film");
}

// Each pass alone, from the same stirred state on both sides, for each model: the film's Project
// is its operator on every level, the surfactant solve and the update; its Advect the drag of
// the air flow.
class FluidPassGpu : public GpuTest, public ::testing::WithParamInterface<PassAndModel> {};

TEST_P(FluidPassGpu, MatchesCpu) {
    const auto [pass, model] = GetParam();
    const Scene s = load("icosahedron.gltf", 16); // extraordinary corners, a refined cage
    FluidParams params;
    params.model = model;
    params.resolution = 16;
    params.drainage = 0.2;
    params.evaporation = 60.0;
    CpuFluidSolver cpu(s.grid, params);
    for (int i = 0; i < 3; ++i) cpu.step(stir()); // a state with flow in it
    const FluidState start = cpu.state();
    GpuFluidSolver gpu(context(), s.grid, params);
    gpu.setState(start);
    cpu.runPass(pass, stir());
    gpu.runPass(pass, stir());
    const Difference d = compare(s.grid, cpu.state(), gpu.state());
    const Difference moved = compare(s.grid, start, gpu.state());
    std::printf("pass %d: velocity %.2g thickness %.2g surfactant %.2g (the pass changed them by %.2g %.2g %.2g)\n",
                int(pass), d.velocity, d.thickness, d.surfactant, moved.velocity, moved.thickness, moved.surfactant);
    if (pass != FluidPass::Ghosts) EXPECT_GT(std::max({moved.velocity, moved.thickness, moved.surfactant}), 1e-4);
    expectWithin(d, 1e-5);
}

// Stencil passes take columns of BUBBLE_FLUID_ROWS cells (fluid/columns.h): at 18 cells a side
// the top column of each patch has 2, and at the next level (9) 1, which the passes must
// neither overrun into the ghost ring and the next patch nor leave out. The restriction to that
// level (which halves exactly) sums its fine cells in windows of their own (halvedResiduals).
TEST_F(GpuTest, FluidPassesOverShortColumnsMatchCpu) {
    const Scene s = load("icosahedron.gltf", 18);
    ASSERT_NE(s.grid.n % BUBBLE_FLUID_ROWS, 0u);
    ASSERT_NE(s.grid.levels.at(1).n % BUBBLE_FLUID_ROWS, 0u);
    FluidParams params;
    params.resolution = 18;
    expectPassesMatchCpu(context(), s.grid, params, "the film");
}

INSTANTIATE_TEST_SUITE_P(Passes, FluidPassGpu,
                         ::testing::Combine(::testing::Values(FluidPass::Ghosts, FluidPass::Advect, FluidPass::Diffuse,
                                                              FluidPass::Project, FluidPass::Volume),
                                            ::testing::Values(FilmModel::Chemomechanical, FilmModel::Stam)),
                         passName);

// The film's closed form on the GPU too: from a uniform film with the air still, the cube
// settles to ln h = const - z / l (film-physics.md section 4), and its volume and surfactant are
// kept.
TEST_F(GpuTest, FilmSettlesToTheClosedFormStratification) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    params.air_flow = 0;
    params.surfactant = 1e-7;
    params.thickness_min_nm = params.thickness_max_nm = 500;
    GpuFluidSolver gpu(context(), s.grid, params);
    const FilmFigures start = filmFigures(s.grid, params, gpu.state().cells);
    for (int step = 0; step < 240; ++step) gpu.step({});
    const FluidState end = gpu.state();
    const FluidGrid& g = s.grid;
    double w = 0, mz = 0, ml = 0, szz = 0, szl = 0;
    auto each = [&](auto&& f) {
        for (uint32_t p = 0; p < g.patches; ++p)
            for (int y = 0; y < int(g.n); ++y)
                for (int x = 0; x < int(g.n); ++x) f(g.index(int(p), x, y));
    };
    each([&](uint32_t i) {
        const double a = g.cell_pos[i].w;
        w += a, mz += a * g.cell_inv[i].w * params.metres_per_unit, ml += a * std::log(double(end.cells[i].z));
    });
    mz /= w, ml /= w;
    each([&](uint32_t i) {
        const double a = g.cell_pos[i].w, z = g.cell_inv[i].w * params.metres_per_unit - mz;
        szz += a * z * z, szl += a * z * (std::log(double(end.cells[i].z)) - ml);
    });
    const FilmFigures f = filmFigures(g, params, end.cells);
    const double l = 2.0 * kGasConstant * params.temperature * (params.surfactant / (f.thickness_mean_nm * 1e-9)) /
                     (kLiquidDensity * modelGravity(params));
    std::printf("GPU film: slope %.5g 1/m, closed form %.5g 1/m\n", szl / szz, -1.0 / l);
    EXPECT_NEAR(szl / szz * -l, 1.0, 0.05);
    EXPECT_NEAR(f.volume_m3 / start.volume_m3, 1.0, 1e-6);
    EXPECT_NEAR(f.surfactant_mol / start.surfactant_mol, 1.0, 1e-6);
}

// The viewer's panel switches the model on a running solver: back to Stam's, the grid's own
// operator replaces the film's, and the steps match a CPU reference that ran Stam's all along
// from the same state.
TEST_F(GpuTest, SwitchingTheModelOnARunningSolverMatchesAFreshOne) {
    const Scene s = load("cube.gltf", 16);
    FluidParams film;
    film.resolution = 16;
    GpuFluidSolver gpu(context(), s.grid, film);
    CpuFluidSolver first(s.grid, film);
    stepBoth(first, gpu, 3, "film");
    FluidParams stam = film;
    stam.model = FilmModel::Stam;
    gpu.setParams(stam);
    CpuFluidSolver cpu(s.grid, stam);
    cpu.setState(gpu.state());
    stepBoth(cpu, gpu, 3, "stam after the film");
    expectWithin(compare(s.grid, cpu.state(), gpu.state()), 1e-5, "stam after the film");
    gpu.setParams(film); // and on to the film again: its coarser levels built from the coefficients it held
    CpuFluidSolver again(s.grid, film);
    again.setState(gpu.state());
    stepBoth(again, gpu, 3, "the film after stam");
    expectWithin(compare(s.grid, again.state(), gpu.state()), 5e-5, "the film after stam");
}

// Steps recorded ahead of their results, as the viewer records them, while evaporation lowers
// the film volume: the buoyancy reference and the drainage follow the GPU's own volume target
// (the host's copy stays at the start), so they match the CPU's steps.
TEST_F(GpuTest, RecordedStepsFollowEvaporationAsCpuDoes) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.model = FilmModel::Stam; // its buoyancy and drainage read the mean thickness
    params.resolution = 16;
    params.evaporation = 300.0; // nm/s: the mean thickness drops by a tenth within 20 steps
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    const double volume_start = cpu.state().volumeTarget();
    for (int step = 0; step < 20; ++step) {
        cpu.step(stir());
        context().submitOnce([&](VkCommandBuffer cmd) { gpu.recordStep(cmd, stir()); });
    }
    EXPECT_LT(cpu.state().volumeTarget(), 0.9 * volume_start);
    EXPECT_NEAR(gpu.state().volumeTarget(), cpu.state().volumeTarget(), 1e-5 * volume_start);
    const Difference d = compare(s.grid, cpu.state(), gpu.state());
    std::printf("recorded steps: velocity %.2g thickness %.2g\n", d.velocity, d.thickness);
    EXPECT_LT(d.velocity, 1e-4);
    EXPECT_LT(d.thickness, 1e-5);
    EXPECT_LT(d.surfactant, 1e-5);
}

TEST_F(GpuTest, MacCormackAdvectionMatchesCpu) {
    const Scene s = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    params.maccormack = true;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    for (int step = 0; step < 5; ++step) {
        cpu.step(stir());
        gpu.step(stir());
    }
    const Difference d = compare(s.grid, cpu.state(), gpu.state());
    expectWithin(d, 1e-5);
}

// Other topologies and multigrid depths: a torus, an open film with walls, 54 patches with
// valence-3 and -5 vertices, and sizes that do not halve exactly (18, 9, 5, 3, 2).
TEST_F(GpuTest, FluidOnOtherSurfacesMatchesCpu) {
    for (const auto [name, n] : {std::pair{"torus.gltf", 16u}, {"ring_film.gltf", 16u}, {"bubble.gltf", 16u}, {"cube.gltf", 18u}}) {
        const Scene s = load(name, n);
        FluidParams params;
        params.resolution = n;
        CpuFluidSolver cpu(s.grid, params);
        GpuFluidSolver gpu(context(), s.grid, params);
        stepBoth(cpu, gpu, 5, name);
        const Difference d = compare(s.grid, cpu.state(), gpu.state());
        expectWithin(d, 1e-5, name);
    }
}

// What `simulate` and `render` run by default: 64 cells a side, where step() takes the large
// levels' multigrid passes as interior and ghost dispatches. Tolerances leave room for fused
// multiply-add and fast math on real GPUs.
TEST_F(GpuTest, FluidAt64CellsThroughTheSplitMultigridMatchesCpu) {
    const Scene s = load("cube.gltf", 64);
    FluidParams params;
    params.resolution = 64;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    stepBoth(cpu, gpu, 6, "cube at 64");
    const Difference d = compare(s.grid, cpu.state(), gpu.state());
    std::printf("64 cells a side: velocity %.2g thickness %.2g surfactant %.2g\n", d.velocity, d.thickness, d.surfactant);
    expectWithin(d, 1e-4);
    EXPECT_LT(ghostDifference(s.grid, cpu.state(), gpu.state()), 1e-4);
}

// More patches than any shipped scene has (128 > the torus's 96): dispatches over many patches.
TEST_F(GpuTest, FluidOnMorePatchesMatchesCpu) {
    const PolygonSoup soup = makeTorusSoup(16, 8);
    Scene s{buildSubdivisionSurface(soup, "torus 16 x 8"), {}};
    ASSERT_EQ(s.surface.limit.patchCount(), 128);
    s.grid = buildFluidGrid(s.surface, 16);
    FluidParams params;
    params.resolution = 16;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    stepBoth(cpu, gpu, 5, "torus 16 x 8");
    const Difference d = compare(s.grid, cpu.state(), gpu.state());
    expectWithin(d, 1e-4);
}

// Settings under which a solve takes exactly one V-cycle.
FluidParams oneCycle(const FluidGrid& grid) {
    FluidParams params;
    params.resolution = grid.n;
    params.max_pressure_cycles = 1;
    params.residual = 0;
    return params;
}

// One V-cycle, stage for stage: with the cycle cap at 1 the pressure after the projection is
// what one pass through the schedule gives, so a GPU stage that differs from the CPU
// reference's (a level dispatch, the coarse cycle's loop over the table, a dispatched Chebyshev
// sweep) shows here, where a converged solve would hide it.
double pressureDifferenceAfterOneCycle(vk::Context& context, const FluidGrid& grid) {
    const FluidParams params = oneCycle(grid);
    CpuFluidSolver cpu(grid, params);
    GpuFluidSolver gpu(context, grid, params);
    cpu.runPass(FluidPass::Advect, stir());
    gpu.runPass(FluidPass::Advect, stir());
    cpu.runPass(FluidPass::Project, {});
    gpu.runPass(FluidPass::Project, {});
    const std::vector<float> a = cpu.state().pressure, b = gpu.state().pressure;
    double scale = 0, difference = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        scale = std::max(scale, double(std::abs(a[i])));
        difference = std::max(difference, double(std::abs(a[i] - b[i])));
    }
    EXPECT_GT(scale, 0);
    return difference / scale;
}

// The residual a step reports after its one V-cycle (which the cycle's last pass measures):
// the GPU's relative to the CPU reference's.
double reportedResidualDifferenceAfterOneCycle(vk::Context& context, const FluidGrid& grid) {
    const FluidParams params = oneCycle(grid);
    CpuFluidSolver cpu(grid, params);
    GpuFluidSolver gpu(context, grid, params);
    const StepReport a = cpu.step(stir()), b = gpu.step(stir());
    EXPECT_EQ(a.pressure_cycles, 1);
    EXPECT_EQ(b.pressure_cycles, 1);
    EXPECT_GT(a.residual, 0.0);
    EXPECT_LT(a.residual, 0.5) << "a cycle cuts the residual";
    return std::abs(a.residual - b.residual) / a.residual;
}

TEST_F(GpuTest, OneVCycleMatchesCpuThroughTheCoarseCycleKernel) {
    const Scene s = load("cube.gltf", 16); // levels 16, 8, 4, 2: the kernel takes all but the first
    EXPECT_LT(pressureDifferenceAfterOneCycle(context(), s.grid), 1e-5);
    EXPECT_LT(reportedResidualDifferenceAfterOneCycle(context(), s.grid), 1e-3);
}

TEST_F(GpuTest, OneVCycleMatchesCpuThroughTheSplitLevelPasses) {
    const Scene s = load("cube.gltf", 64);
    EXPECT_LT(pressureDifferenceAfterOneCycle(context(), s.grid), 1e-5);
    EXPECT_LT(reportedResidualDifferenceAfterOneCycle(context(), s.grid), 1e-3);
}

TEST_F(GpuTest, OneVCycleMatchesCpuWithTheCoarsestLevelSweptByDispatches) {
    // 768 patches: the coarsest level is the aggregate level below the patches' levels, one
    // unknown a patch, swept by dispatches over its rows.
    const PolygonSoup soup = makeTorusSoup(32, 24);
    Scene s{buildSubdivisionSurface(soup, "torus 32 x 24"), {}};
    s.grid = buildFluidGrid(s.surface, 16);
    EXPECT_LT(pressureDifferenceAfterOneCycle(context(), s.grid), 1e-5);
    EXPECT_LT(reportedResidualDifferenceAfterOneCycle(context(), s.grid), 1e-3);
}

// Every device profile (vk/device_profile.h) computes the same flow: its columns, workgroups,
// reads and coarse-cycle levels change how the passes run, not what they compute. On lavapipe,
// for each profile: the short columns' passes of both models, a chain of steps, and one V-cycle
// through the coarse cycle and through the split level passes, within the tolerances of the
// tests above.
class FlowUnderProfile : public GpuTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(FlowUnderProfile, MatchesCpu) {
    useProfile(GetParam());
    ASSERT_STREQ(context().profile().name, GetParam().c_str());
    const Scene ico = load("icosahedron.gltf", 18);
    for (FilmModel model : {FilmModel::Chemomechanical, FilmModel::Stam}) {
        FluidParams params;
        params.model = model;
        params.resolution = 18;
        expectPassesMatchCpu(context(), ico.grid, params, model == FilmModel::Stam ? "Stam" : "film");
    }
    const Scene cube = load("cube.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    CpuFluidSolver cpu(cube.grid, params);
    GpuFluidSolver gpu(context(), cube.grid, params);
    stepBoth(cpu, gpu, 6, "cube at 16");
    expectWithin(compare(cube.grid, cpu.state(), gpu.state()), 5e-5, "cube at 16");
    EXPECT_LT(ghostDifference(cube.grid, cpu.state(), gpu.state()), 5e-5);
    EXPECT_LT(pressureDifferenceAfterOneCycle(context(), cube.grid), 1e-5);
    EXPECT_LT(pressureDifferenceAfterOneCycle(context(), load("cube.gltf", 64).grid), 1e-5);
    // What the host reads of the control buffer (or of its copy, where the profile keeps it on
    // the device): whether a solve that outruns its first submission goes on, and the volume
    // target that evaporation lowers in steps recorded ahead of their results.
    FluidParams tight = params;
    tight.residual = 1e-5;
    tight.evaporation = 300.0;
    CpuFluidSolver cpu_tight(cube.grid, tight);
    GpuFluidSolver gpu_tight(context(), cube.grid, tight);
    const double volume_start = cpu_tight.state().volumeTarget();
    const StepReport first = gpu_tight.step(stir());
    EXPECT_GT(first.pressure_cycles, 2);
    EXPECT_NEAR(cpu_tight.step(stir()).pressure_cycles, first.pressure_cycles, 1);
    stepBoth(cpu_tight, gpu_tight, 2, "a tight solve");
    for (int step = 0; step < 5; ++step) {
        cpu_tight.step(stir());
        context().submitOnce([&](VkCommandBuffer cmd) { gpu_tight.recordStep(cmd, stir()); });
    }
    EXPECT_LT(cpu_tight.state().volumeTarget(), 0.99 * volume_start);
    EXPECT_NEAR(gpu_tight.state().volumeTarget(), cpu_tight.state().volumeTarget(), 1e-5 * volume_start);
    expectWithin(compare(cube.grid, cpu_tight.state(), gpu_tight.state()), 1e-4, "a tight solve");
}

std::vector<std::string> profileNames() {
    std::vector<std::string> names;
    for (const vk::DeviceProfile& profile : vk::deviceProfiles()) names.push_back(profile.name);
    return names;
}

INSTANTIATE_TEST_SUITE_P(Profiles, FlowUnderProfile, ::testing::ValuesIn(profileNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

// The film's surfactant solve on a mesh of many patches: its aggregate level's Galerkin operator
// (A P, then P^T A P) built by the GPU from the film's own coarsest level at every step that
// restricts the coarser levels, and within the solve where it finds them stale, as the CPU
// reference builds it; the steps match and converge.
TEST_F(GpuTest, FilmOnManyPatchesThroughTheAggregateLevelMatchesCpu) {
    const PolygonSoup soup = makeTorusSoup(32, 24);
    Scene s{buildSubdivisionSurface(soup, "torus 32 x 24"), {}};
    s.grid = buildFluidGrid(s.surface, 16);
    ASSERT_EQ(s.grid.aggregate_levels.size(), 1u);
    EXPECT_EQ(s.grid.aggregate_levels[0].rows, 768u);
    FluidParams params;
    params.resolution = 16;
    CpuFluidSolver cpu(s.grid, params);
    GpuFluidSolver gpu(context(), s.grid, params);
    gpu.setProfiling(true);
    for (int step = 0; step < 2; ++step) {
        const StepReport rc = cpu.step(stir()), rg = gpu.step(stir());
        EXPECT_EQ(rc.pressure_cycles, rg.pressure_cycles) << "step " << step;
        EXPECT_LT(rg.pressure_cycles, params.max_pressure_cycles) << "step " << step; // converged, not capped
        EXPECT_LT(rg.residual, params.residual) << "step " << step;
        expectWithin(compare(s.grid, cpu.state(), gpu.state()), 5e-5, "step " + std::to_string(step));
    }
    uint64_t built = 0;
    for (const GpuFluidSolver::PassTime& t : gpu.passTimes())
        if (t.pass == "multigrid_aggregate_galerkin") built += t.dispatches;
    EXPECT_GE(built, 1u); // the first step restricts the coarser levels, and builds the aggregate level's operator
}

// A GPU solver whose grid's geometry changed (the surface moved: rebuildFluidGeometry, then
// geometryChanged) steps as one made on the new geometry does, to the bit, and as the CPU
// reference on it does; the same buffers and sets serve, a new coarsest solve's sweeps too.
TEST_F(GpuTest, FlowFollowsItsGridsNewGeometry) {
    Scene s = load("bubble.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    GpuFluidSolver moving(context(), s.grid, params);
    for (int i = 0; i < 3; ++i) moving.step(stir());
    FluidState state = moving.state();
    state.coarse_film_coefficients.clear(); // the coarser levels' film coefficients belong to the old shape
    std::vector<glm::dvec3> cage = s.surface.limit.cagePositions();
    for (glm::dvec3& p : cage) p = glm::dvec3(1.3 * p.x + 0.2 * p.y, p.y + 0.1 * std::sin(3.0 * p.x), 0.9 * p.z);
    s.surface.limit.setCagePositions(cage);
    const uint32_t sweeps_before = s.grid.coarse_sweeps;
    rebuildFluidGeometry(s.grid, s.surface);
    std::printf("coarsest solve: %u sweeps before, %u after\n", sweeps_before, s.grid.coarse_sweeps);
    moving.geometryChanged();
    moving.setState(state);
    const FluidGrid fresh_grid = buildFluidGrid(s.surface, 16);
    GpuFluidSolver fresh(context(), fresh_grid, params);
    fresh.setState(state);
    CpuFluidSolver cpu(fresh_grid, params);
    cpu.setState(state);
    for (int i = 0; i < 3; ++i) {
        const StepReport a = moving.step(stir()), b = fresh.step(stir());
        EXPECT_EQ(a.pressure_cycles, b.pressure_cycles) << "step " << i;
        cpu.step(stir());
    }
    const FluidState a = moving.state(), b = fresh.state();
    EXPECT_EQ(std::memcmp(a.cells.data(), b.cells.data(), a.cells.size() * sizeof(glm::vec4)), 0);
    expectWithin(compare(fresh_grid, cpu.state(), a), 5e-5, "the moved geometry against the CPU reference");
}

} // namespace
} // namespace bubble
