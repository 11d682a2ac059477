// The library's Simulation on the CPU reference: settings by the table's keys, the state out,
// checkpoints in, and what its stats say.
#include "simulation/simulation.h"

#include <gtest/gtest.h>

#include <cstring>

#include <filesystem>
#include <stdexcept>

namespace bubble {
namespace {

SimulationSettings cubeOnTheCpu() {
    SimulationSettings s;
    s.scene = std::string(BUBBLE_SCENES_DIR) + "/cube.gltf";
    s.cpu = true;
    s.set("resolution", 16);
    s.warn = [](const std::string& text) { ADD_FAILURE() << "unexpected warning: " << text; };
    return s;
}

TEST(Simulation, SettingsAreCheckedAgainstTheTableByKey) {
    SimulationSettings s;
    try {
        s.set("air_flow", 5);
        FAIL() << "air_flow 5 was taken";
    } catch (const SettingError& e) {
        EXPECT_EQ(e.name(), "air_flow");
        EXPECT_EQ(e.value(), 5);
        EXPECT_STREQ(e.what(), "air_flow: 5 is outside [0, 2] m/s");
    }
    EXPECT_THROW(s.set("resolution", 17), SettingError);
    EXPECT_THROW(s.set("no_such_key", 1), std::out_of_range);
    s.name = [](std::string_view key) { return "--" + std::string(key); }; // messages name it as the client does
    try {
        s.set("dt", 1);
        FAIL() << "dt 1 was taken";
    } catch (const SettingError& e) {
        EXPECT_EQ(e.name(), "--dt");
    }
    EXPECT_TRUE(s.values.empty());
}

TEST(Simulation, ResolvesTheSceneWithItsSettingsOver) {
    SimulationSettings s = cubeOnTheCpu();
    s.set("thickness_min_nm", 300);
    s.set("thickness_max_nm", 300);
    s.set("seed", 7);
    const Simulation sim(s);
    EXPECT_EQ(sim.params().resolution, 16u);
    EXPECT_EQ(sim.params().seed, 7u);
    EXPECT_EQ(sim.params().thickness_max_nm, 300);
    for (float h : sim.thicknessNm()) EXPECT_EQ(h, 300.0f);
    s.set("thickness_max_nm", 0);
    s.set("thickness_min_nm", 0);
    EXPECT_THROW(Simulation{s}, InputError); // a film of no volume
    SimulationSettings late = cubeOnTheCpu();
    late.set("burst_time", 1);
    EXPECT_THROW(Simulation{late}, InputError); // a burst time with no place
}

TEST(Simulation, StepsReportAndResumeAsStraightThrough) {
    Simulation a(cubeOnTheCpu());
    const size_t cells = size_t(a.grid().patches) * a.grid().n * a.grid().n;
    a.step(3);
    EXPECT_EQ(a.totalSteps(), 3u);
    EXPECT_EQ(a.thicknessNm().size(), cells);
    EXPECT_EQ(a.velocityWorld().size(), cells);
    EXPECT_EQ(a.cellPositions().size(), cells);
    const nlohmann::json stats = a.stats();
    EXPECT_EQ(stats["steps"], 3);
    EXPECT_EQ(stats["solver"], "cpu");
    EXPECT_NEAR(stats["volume_end"].get<double>(), stats["volume_start"].get<double>(), 1e-6 * stats["volume_start"].get<double>());

    const std::string path = (std::filesystem::temp_directory_path() / "bubble_simulation_test.bubblestate").string();
    a.saveState(path);
    a.step(2);
    Simulation b(cubeOnTheCpu());
    b.loadState(path);
    EXPECT_EQ(b.totalSteps(), 3u);
    b.step(2);
    EXPECT_EQ(a.thicknessNm(), b.thicknessNm());
    EXPECT_EQ(a.cellTable(), b.cellTable());
    std::filesystem::remove(path);
    EXPECT_THROW(b.renderer(), std::runtime_error); // no GPU, no images
}

// The bubble's own shape on the CPU reference: squashed, it rings (its height passes round and
// beyond), the surface it gives the flow keeps the enclosed volume and the film its liquid, and a
// resumed run steps as the straight one.
TEST(Simulation, SquashedBubbleRingsAndResumesAsStraightThrough) {
    SimulationSettings settings = cubeOnTheCpu();
    settings.scene = std::string(BUBBLE_SCENES_DIR) + "/bubble.gltf";
    settings.shape_dynamics = true;
    settings.set("squash", 0.8);
    settings.set("dt", 0.005);
    settings.set("evaporation", 0); // the scene's own thins it
    Simulation a(settings);
    a.step(4);
    const std::string path = (std::filesystem::temp_directory_path() / "bubble_shape_test.bubblestate").string();
    a.saveState(path);
    a.step(4);
    const nlohmann::json stats = a.stats();
    EXPECT_TRUE(stats["shape_dynamics"].get<bool>());
    EXPECT_GT(stats["shape_height_max_m"].get<double>(), 1.1 * stats["shape_height_min_m"].get<double>());
    EXPECT_NEAR(stats["shape_surface_volume_m3"].get<double>() / stats["shape_volume_start_m3"].get<double>(), 1.0, 1e-2);
    EXPECT_NEAR(stats["volume_end"].get<double>() / stats["volume_start"].get<double>(), 1.0, 1e-6);
    Simulation b(settings);
    b.loadState(path);
    b.step(4);
    EXPECT_EQ(a.cellTable(), b.cellTable());
    std::filesystem::remove(path);
    settings.shape_dynamics = false; // a squash needs it
    EXPECT_THROW(Simulation{settings}, InputError);
}

// What an interactive client changes while the film flows: the physics take effect from the next
// step as if the run had started with them, the flow's clock runs on at a new dt, and a reset
// brings the scene's film back under the physics then.
TEST(Simulation, LivePhysicsTakeEffectAndResetStartsAfresh) {
    SimulationSettings evaporating = cubeOnTheCpu();
    evaporating.set("evaporation", 20);
    Simulation direct(evaporating);
    direct.step(3);
    Simulation live(cubeOnTheCpu());
    FluidParams params = live.params();
    params.evaporation = 20;
    params.resolution = 32; // the grid's stays
    live.setPhysics(params, live.burstParams());
    EXPECT_EQ(live.params().resolution, 16u);
    live.step(3);
    EXPECT_EQ(live.thicknessNm(), direct.thicknessNm());

    const double before = live.time();
    params.dt = 2 * live.params().dt;
    live.setPhysics(params, live.burstParams());
    EXPECT_DOUBLE_EQ(live.time(), before);
    live.step(1);
    EXPECT_NEAR(live.time(), before + params.dt, 1e-12);
    EXPECT_EQ(live.flowProblem(), "");

    params.thickness_min_nm = params.thickness_max_nm = 250;
    live.setPhysics(params, live.burstParams());
    live.reset();
    EXPECT_EQ(live.totalSteps(), 0u);
    EXPECT_EQ(live.time(), 0.0);
    for (float h : live.thicknessNm()) EXPECT_EQ(h, 250.0f);
}

// The burst where a client asks for it, and the scene's scheduled one once its time has come.
TEST(Simulation, BurstsWhereAskedAndWhenScheduled) {
    Simulation sim(cubeOnTheCpu());
    sim.step(2);
    EXPECT_FALSE(sim.burstStart());
    sim.burstAt(glm::dvec3(0, 5, 0));
    ASSERT_TRUE(sim.burstStart());
    EXPECT_DOUBLE_EQ(*sim.burstStart(), 2 * sim.params().dt);
    EXPECT_TRUE(sim.bursting());
    sim.step(1); // the burst's clock a step on
    EXPECT_GT(sim.burstClock(), 0.0);
    EXPECT_GT(sim.figures().burst.area_fraction, 0.0);

    // (step() pokes the scheduled burst itself; a client that records its steps asks.)
    SimulationSettings scheduled = cubeOnTheCpu();
    scheduled.burst_at = glm::dvec3(0, 5, 0);
    scheduled.set("burst_time", 0.05);
    EXPECT_FALSE(Simulation(scheduled).scheduledBurst()); // not yet, at 0 s
    scheduled.set("burst_time", 0);
    Simulation due(scheduled);
    const std::optional<glm::dvec3> at = due.scheduledBurst();
    ASSERT_TRUE(at);
    EXPECT_EQ(*at, glm::dvec3(0, 5, 0));
    EXPECT_FALSE(due.scheduledBurst()); // once
}

// The library's simulation follows a moved surface: its grid's geometry is the moved surface's,
// over the same topology, and the flow goes on from the film it held.
TEST(Simulation, ReshapedSurfaceCarriesTheFlowOn) {
    Simulation sim(cubeOnTheCpu());
    sim.step(2);
    std::vector<glm::dvec3> cage = sim.surface().limit.cagePositions();
    for (glm::dvec3& p : cage) p.y *= 1.5;
    const std::vector<gpu::GhostEntry> ghosts = sim.grid().ghosts;
    sim.reshape(cage);
    SubdivisionSurface moved = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf");
    moved.limit.setCagePositions(cage);
    const FluidGrid fresh = buildFluidGrid(moved, sim.grid().n);
    EXPECT_EQ(sim.grid().cell_pos.size(), fresh.cell_pos.size());
    EXPECT_EQ(std::memcmp(sim.grid().cell_pos.data(), fresh.cell_pos.data(), fresh.cell_pos.size() * sizeof(glm::vec4)), 0);
    EXPECT_EQ(sim.grid().ghosts.size(), ghosts.size());
    EXPECT_NEAR(sim.grid().area, fresh.area, 1e-12 * fresh.area);
    sim.step(3);
    EXPECT_EQ(sim.totalSteps(), 5u);
    EXPECT_EQ(sim.figures().film.nonfinite, 0u);
}

// A stretched film thins: each cell keeps its liquid and surfactant (h and G times its area), so
// the film's volume and surfactant stay and its mean thickness falls with its area; the velocity
// keeps its speed. A rigid turn changes nothing the film holds in its own frame.
TEST(Simulation, ReshapedFilmThinsAsItStretchesAndKeepsItsSpeed) {
    Simulation sim(cubeOnTheCpu());
    sim.step(5);
    const Simulation::Figures before = sim.figures();
    const FluidState state_before = sim.state();
    const std::vector<glm::dvec3> speed_before = sim.velocityWorld();
    std::vector<glm::dvec3> cage = sim.surface().limit.cagePositions();
    for (glm::dvec3& p : cage) p.y *= 2.0;
    sim.reshape(cage);
    const Simulation::Figures stretched = sim.figures();
    EXPECT_NEAR(stretched.film.volume_m3, before.film.volume_m3, 1e-6 * before.film.volume_m3);
    EXPECT_NEAR(stretched.film.surfactant_mol, before.film.surfactant_mol, 1e-6 * before.film.surfactant_mol);
    EXPECT_GT(stretched.area_m2, 1.4 * before.area_m2);
    EXPECT_NEAR(stretched.extent_m.y, 2.0 * before.extent_m.y, 1e-6);
    EXPECT_NEAR(stretched.extent_m.x, before.extent_m.x, 1e-9);
    // Where the area doubled the film is half as thick: the mean over the area falls by the area's ratio.
    const double thinning = stretched.film.thickness_mean_nm / before.film.thickness_mean_nm;
    EXPECT_NEAR(thinning, before.area_m2 / stretched.area_m2, 1e-3);
    const std::vector<glm::dvec3> speed_after = sim.velocityWorld();
    for (size_t i = 0; i < speed_after.size(); ++i)
        ASSERT_NEAR(glm::length(speed_after[i]), glm::length(speed_before[i]), 1e-5 * glm::length(speed_before[i]) + 1e-12) << i;

    // A quarter turn about z, back from the stretch: in its own frame the film is as it was.
    Simulation turned(cubeOnTheCpu());
    turned.step(5);
    std::vector<glm::dvec3> turn = turned.surface().limit.cagePositions();
    for (glm::dvec3& p : turn) p = glm::dvec3(-p.y, p.x, p.z);
    turned.reshape(turn);
    const FluidState after = turned.state();
    forEachInterior(turned.grid(), [&](int, int, int, int index) {
        const glm::vec4 a = state_before.cells[size_t(index)], b = after.cells[size_t(index)];
        for (int k = 0; k < 4; ++k) ASSERT_NEAR(b[k], a[k], 1e-4f * std::abs(a[k]) + 1e-9f) << index << " " << k;
    });
    EXPECT_NO_THROW(turned.step(3));
    EXPECT_EQ(turned.figures().film.nonfinite, 0u);
}

} // namespace
} // namespace bubble
