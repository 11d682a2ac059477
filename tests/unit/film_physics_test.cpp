// The chemomechanical film on the CPU reference against closed forms and invariants
// (film-physics.md section 4): the equilibrium stratification ln h = const - z / l, conservation
// of film volume and surfactant, the incompressible limit, a film the air keeps alive, thin film
// rising, and evaporation to black film with nothing negative or NaN at the ranges' extremes.
#include "fluid/cpu_solver.h"
#include "fluid/step_plan.h"
#include "fluid/state_fields.h"
#include "scene/scene_settings.h"
#include "scene/setting_ranges.h"

#include "support/fluid_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

namespace bubble {
namespace {

using testing::forInterior;

std::unique_ptr<testing::FluidScene> load(const char* name, uint32_t n) { return testing::loadFluidScene(name, n); }


// A film at rest with no air: what the equilibrium tests start from.
FluidParams calm(uint32_t n) {
    FluidParams p;
    p.resolution = n;
    p.air_flow = 0;
    p.thickness_min_nm = p.thickness_max_nm = 500;
    return p;
}

double height(const FluidGrid& g, uint32_t i) { return g.cell_inv[i].w; } // scene units

// The area-weighted least-squares slope of ln h against height (metres).
double logThicknessSlope(const FluidGrid& g, const FluidParams& p, const FluidState& s) {
    double w = 0, mz = 0, ml = 0;
    forInterior(g, [&](uint32_t i) {
        const double a = g.cell_pos[i].w;
        w += a, mz += a * height(g, i) * p.metres_per_unit, ml += a * std::log(double(s.cells[i].z));
    });
    mz /= w, ml /= w;
    double szz = 0, szl = 0;
    forInterior(g, [&](uint32_t i) {
        const double a = g.cell_pos[i].w, z = height(g, i) * p.metres_per_unit - mz;
        szz += a * z * z, szl += a * z * (std::log(double(s.cells[i].z)) - ml);
    });
    return szl / szz;
}

// l = 2 RT c0 / (rho g), c0 = G0 / h_mean.
double decayLength(const FluidParams& p, double h_mean_nm) {
    return 2.0 * kGasConstant * p.temperature * (p.surfactant / (h_mean_nm * 1e-9)) / (kLiquidDensity * modelGravity(p));
}

double meanThickness(const FluidGrid& g, const FluidState& s) { return filmVolume(g, s.cells) / g.area; }

class Equilibrium : public ::testing::TestWithParam<const char*> {};

// From a uniform film, with the air off, the bubble settles to ln h = const - z / l: the fitted
// slope within 5% of -1 / l (G0 = 1e-7 mol/m^2: l of a few centimetres, a clear slope), and the
// film comes to rest.
TEST_P(Equilibrium, SlopeOfLnThicknessIsMinusOneOverTheDecayLength) {
    const auto s = load(GetParam(), 16);
    FluidParams p = calm(16);
    p.surfactant = 1e-7;
    CpuFluidSolver solver(s->grid, p);
    for (int step = 0; step < 240; ++step) solver.step({});
    const FluidState end = solver.state();
    const double slope = logThicknessSlope(s->grid, p, end), expected = -1.0 / decayLength(p, meanThickness(s->grid, end));
    std::printf("%s: slope %.5g 1/m, closed form %.5g 1/m; kinetic energy %.3g J\n", GetParam(), slope, expected,
                filmFigures(s->grid, p, end.cells).kinetic_energy_j);
    EXPECT_NEAR(slope / expected, 1.0, 0.05);
    EXPECT_LT(filmFigures(s->grid, p, end.cells).kinetic_energy_j, 1e-12); // at rest (it starts sloshing at ~1e-9 J)
}

INSTANTIATE_TEST_SUITE_P(Scenes, Equilibrium, ::testing::Values("bubble.gltf", "cube.gltf"),
                         [](const auto& info) { return std::string(info.param).substr(0, std::string(info.param).find('.')); });

// Without evaporation the film's volume and its surfactant stay within 1e-6 of their start over
// 1000 steps of the default film (air flow on, a stirred start).
TEST(FilmPhysics, VolumeAndSurfactantAreConservedOver1000Steps) {
    const auto s = load("cube.gltf", 16);
    FluidParams p;
    p.resolution = 16;
    CpuFluidSolver solver(s->grid, p);
    const FluidState start = solver.state();
    const FilmFigures before = filmFigures(s->grid, p, start.cells);
    StepInput stir;
    stir.splats.push_back({glm::vec3(0.8f, 0.3f, 0.2f), 0.4f, glm::vec3(0.0f, 3.0f, -2.0f)});
    for (int step = 0; step < 1000; ++step) solver.step(step < 30 ? stir : StepInput{});
    const FilmFigures after = filmFigures(s->grid, p, solver.state().cells);
    std::printf("volume %.9g -> %.9g m^3, surfactant %.9g -> %.9g mol, kinetic energy %.3g J\n", before.volume_m3,
                after.volume_m3, before.surfactant_mol, after.surfactant_mol, after.kinetic_energy_j);
    EXPECT_NEAR(after.volume_m3 / before.volume_m3, 1.0, 1e-6);
    EXPECT_NEAR(after.surfactant_mol / before.surfactant_mol, 1.0, 1e-6);
    EXPECT_GT(after.thickness_max_nm - after.thickness_min_nm, 1.0); // it did move
}

// As RT G0 / (rho h0) grows the film's solve forces div u to 0: with the largest G0 the range
// allows, the film's divergence after its update is below what Stam's projection is asked to
// leave from the same stirred state (its residual tolerance times the divergence before; how far
// below the tolerance a solve lands depends on its last cycle, so not what it happens to leave).
TEST(FilmPhysics, HugeSurfactantGivesTheIncompressibleLimit) {
    const auto s = load("cube.gltf", 16);
    FluidParams film = calm(16);
    film.surfactant = settingRange("surfactant").max;
    film.gravity = 0; // the stir alone drives both
    FluidParams stam = film;
    stam.model = FilmModel::Stam;
    stam.seed_faithful = true; // the projection alone
    StepInput stir;
    stir.splats.push_back({glm::vec3(0.8f, 0.3f, 0.2f), 0.4f, glm::vec3(0.0f, 30.0f, -20.0f)});
    CpuFluidSolver a(s->grid, film), b(s->grid, stam);
    const StepReport ra = a.step(stir), rb = b.step(stir);
    std::printf("cycles: film %d (residual %.3g), stam %d (residual %.3g)\n", ra.pressure_cycles, ra.residual, rb.pressure_cycles, rb.residual);
    const auto [film_before, film_after] = a.divergenceBeforeAfter();
    const auto [stam_before, stam_after] = b.divergenceBeforeAfter();
    std::printf("max |div|: film %.3g -> %.3g, stam %.3g -> %.3g (1/s)\n", film_before, film_after, stam_before, stam_after);
    EXPECT_GT(film_before, 10 * stam_after); // the stir compresses the film
    EXPECT_LT(film_after, stam.residual * stam_before);
    EXPECT_LT(stam_after, stam.residual * stam_before); // as asked
    // A film of ordinary surfactant is compressible: the same stir leaves far more divergence.
    FluidParams soft = film;
    soft.surfactant = 1e-7;
    CpuFluidSolver c(s->grid, soft);
    c.step(stir);
    EXPECT_GT(c.divergenceBeforeAfter().second, 10 * film_after);
}

double kineticEnergyAt(CpuFluidSolver& solver, const FluidGrid& g, const FluidParams& p, double time) {
    while (solver.state().time < time - 1e-9) solver.step({});
    return filmFigures(g, p, solver.state().cells).kinetic_energy_j;
}

// The default air flow keeps the film moving: its kinetic energy after 60 simulated seconds is
// at least 0.3 of its value after 5 s. Without the air the film settles: its first sloshing
// (the initial thickness is uneven) dies away.
TEST(FilmPhysics, AirFlowKeepsTheFilmAliveAndWithoutItTheFilmSettles) {
    const auto s = load("cube.gltf", 16);
    FluidParams p;
    p.resolution = 16;
    p.dt = 1.0 / 30.0;
    CpuFluidSolver windy(s->grid, p);
    const double early = kineticEnergyAt(windy, s->grid, p, 5.0), late = kineticEnergyAt(windy, s->grid, p, 60.0);
    FluidParams still = p;
    still.air_flow = 0;
    CpuFluidSolver calm_film(s->grid, still);
    const double calm_early = kineticEnergyAt(calm_film, s->grid, still, 0.05), calm_late = kineticEnergyAt(calm_film, s->grid, still, 60.0);
    std::printf("kinetic energy with air %.3g J at 5 s, %.3g J at 60 s; without %.3g J at 0.05 s, %.3g J at 60 s\n", early,
                late, calm_early, calm_late);
    EXPECT_GT(late, 0.3 * early);
    EXPECT_GT(late, 100 * calm_late);
    EXPECT_LT(calm_late, 1e-2 * calm_early);
}

// A disc of thinner film (the same surfactant) placed low on the bubble rises: the Marangoni
// term goes as 1 / h.
TEST(FilmPhysics, ThinDiscPlacedLowRises) {
    const auto s = load("bubble.gltf", 24);
    const FluidGrid& g = s->grid;
    FluidParams p = calm(24);
    CpuFluidSolver solver(g, p);
    FluidState start = solver.state();
    double low = INFINITY, high = -INFINITY;
    forInterior(g, [&](uint32_t i) { low = std::min(low, height(g, i)), high = std::max(high, height(g, i)); });
    // Around the film's point on the +z side a quarter of the way up.
    const double target = low + 0.25 * (high - low);
    glm::vec3 centre(0.0f, 0.0f, -1e9f);
    forInterior(g, [&](uint32_t i) {
        const glm::vec3 p(g.cell_pos[i]);
        if (std::abs(height(g, i) - target) < 0.03 * (high - low) && p.z > centre.z) centre = p;
    });
    const float radius = float(0.12 * (high - low));
    forInterior(g, [&](uint32_t i) {
        const float d = glm::length(glm::vec3(g.cell_pos[i]) - centre);
        if (d < radius) start.cells[i].z *= 0.5f; // thinner, its surfactant left as it is
    });
    start.volume_targets = {filmVolume(g, start.cells)};
    solver.setState(start);
    // The disc's height: the mean height of the film's missing thickness.
    auto discHeight = [&](const FluidState& state) {
        const double h_mean = meanThickness(g, state);
        double w = 0, z = 0;
        forInterior(g, [&](uint32_t i) {
            const double deficit = std::max(0.0, 0.9 * h_mean - double(state.cells[i].z)) * g.cell_pos[i].w;
            w += deficit, z += deficit * height(g, i);
        });
        return w > 0 ? z / w : NAN;
    };
    const double before = discHeight(start);
    for (int step = 0; step < 30; ++step) solver.step({});
    const double after = discHeight(solver.state());
    std::printf("thin disc at height %.4g, after 0.5 s %.4g (scene units; the film spans %.3g)\n", before, after, high - low);
    EXPECT_GT(after, before + 0.05 * (high - low));
}

// With evaporation the top thins first and goes below 30 nm (black film) while the bottom is
// still coloured; thickness is never negative.
TEST(FilmPhysics, EvaporationThinsTheTopToBlackFilm) {
    const auto s = load("bubble.gltf", 16);
    const FluidGrid& g = s->grid;
    FluidParams p = calm(16);
    p.surfactant = 1e-7;
    CpuFluidSolver solver(g, p);
    for (int step = 0; step < 120; ++step) solver.step({}); // stratified first
    FluidParams drying = p;
    drying.evaporation = 100;
    drying.rupture_nm = 30; // the record of where it would rupture
    CpuFluidSolver evaporating(g, drying);
    evaporating.setState(solver.state());
    double top_h = INFINITY, bottom_h = INFINITY;
    for (int step = 0; step < 2000 && top_h >= 30.0 - 1e-9; ++step) {
        evaporating.step({});
        top_h = INFINITY;
        bottom_h = INFINITY;
        double low = INFINITY, high = -INFINITY;
        forInterior(g, [&](uint32_t i) { low = std::min(low, height(g, i)), high = std::max(high, height(g, i)); });
        const FluidState state = evaporating.state();
        double min_h = INFINITY;
        forInterior(g, [&](uint32_t i) {
            const double h = state.cells[i].z;
            min_h = std::min(min_h, h);
            ASSERT_GE(h, 0.0);
            if (height(g, i) > high - 0.1 * (high - low)) top_h = std::min(top_h, h);
            if (height(g, i) < low + 0.1 * (high - low)) bottom_h = std::min(bottom_h, h);
        });
        ASSERT_EQ(top_h, min_h) << "the thinnest film is at the top";
        if (top_h == 0) break;
    }
    std::printf("top %.3g nm, bottom %.3g nm when the top went black\n", top_h, bottom_h);
    EXPECT_LT(top_h, 30.0);
    EXPECT_GT(bottom_h, 100.0);
    EXPECT_GT(filmFigures(g, drying, evaporating.state().cells).below_rupture_fraction, 0.0);
}

// Every combination of the ranges' ends for the settings that stiffen or drive the film: no
// NaN, no negative thickness.
TEST(FilmPhysics, ExtremeSettingsStayFiniteAndNonNegative) {
    const auto s = load("icosahedron.gltf", 16);
    const char* keys[] = {"surfactant", "gravity", "air_flow", "air_friction", "viscosity", "dt", "evaporation"};
    int runs = 0;
    for (int corner = 0; corner < 1 << 7; corner += 5) { // a spread of the 128 corners
        FluidParams p;
        p.resolution = 16;
        std::string name;
        for (int k = 0; k < 7; ++k) {
            const SettingRange& r = settingRange(keys[k]);
            const double v = (corner >> k) & 1 ? r.max : r.min;
            for (const PhysicsSetting& row : kPhysicsSettings)
                if (std::string(row.key) == keys[k]) p.*(row.member) = v;
            name += std::string(keys[k]) + "=" + settingNumber(v) + " ";
        }
        p.air_scale = settingRange("air_scale").min;
        CpuFluidSolver solver(s->grid, p);
        StepInput stir;
        stir.splats.push_back({glm::vec3(0.8f, 0.3f, 0.2f), 0.4f, glm::vec3(0.0f, 300.0f, -200.0f)});
        for (int step = 0; step < 20; ++step) solver.step(stir);
        const FilmFigures f = filmFigures(s->grid, p, solver.state().cells);
        EXPECT_EQ(f.nonfinite, 0) << name;
        EXPECT_GE(f.thickness_min_nm, 0.0) << name;
        ++runs;
    }
    EXPECT_EQ(runs, 26);
}


// The default film's start (docs/physics.md): its thickness fills the scene's range, thicker at
// the bottom, with variation the eye can read (tens of nm per mm, resolved by the grid: over two
// cells about twice the change over one); and its surfactant is uniform.
TEST(FilmPhysics, DefaultFilmStartsVariedOnEveryScaleThickerAtTheBottom) {
    for (const uint32_t n : {32u, 64u}) {
        const auto s = load("cube.gltf", n);
        FluidParams p;
        p.resolution = n;
        const FluidState start = initialFluidState(s->grid, p);
        double low = INFINITY, high = -INFINITY, sum_hz = 0, sum_h = 0, sum_z = 0, cells = 0;
        double one = 0, two = 0;
        const StateSlot g = stateSlot(stateField("surfactant"));
        forEachInterior(s->grid, [&](int patch, int x, int y, int i) {
            const double h = start.cells[size_t(i)].z, z = s->grid.cell_pos[size_t(i)].y;
            low = std::min(low, h);
            high = std::max(high, h);
            sum_h += h, sum_z += z, sum_hz += h * z, cells += 1;
            EXPECT_EQ(start.cells[g.plane * s->grid.cellCount() + size_t(i)][int(g.lane)], float(p.surfactant));
            if (x + 2 < int(n)) {
                one += std::abs(start.cells[s->grid.index(patch, x + 1, y)].z - h);
                two += std::abs(start.cells[s->grid.index(patch, x + 2, y)].z - h);
            }
        });
        EXPECT_NEAR(low, p.thickness_min_nm, 1e-3);
        EXPECT_NEAR(high, p.thickness_max_nm, 1e-3);
        EXPECT_LT(sum_hz / cells - sum_h / cells * sum_z / cells, 0.0) << "thicker at the bottom: h and the height covary negatively";
        const FilmPattern f = filmPattern(s->grid, p, start.cells);
        std::printf("cube at %u: %.1f nm/mm, over two cells %.2f times the change over one\n", n, f.thickness_gradient_nm_per_mm,
                    two / one);
        EXPECT_GT(f.thickness_gradient_nm_per_mm, 10.0);
        EXPECT_GT(two / one, 1.5);
    }
}

// The air's eddies (step_plan.cpp airWaves): four octaves a factor of two apart from air_scale
// down, Kolmogorov's speeds (each octave 2^(-1/3) of the one above), an RMS of air_flow in all.
TEST(FilmPhysics, AirFlowHasAKolmogorovSpectrumOfEddies) {
    FluidParams p;
    const auto waves = airWaves(p);
    constexpr int kOctaves = 4, per_octave = BUBBLE_AIR_WAVES / kOctaves;
    double total = 0, octave_speed2[kOctaves] = {}, octave_k[kOctaves] = {};
    for (int k = 0; k < BUBBLE_AIR_WAVES; ++k) {
        const glm::vec4 w = waves[size_t(k)].wave, rate = waves[size_t(k)].rate;
        const double wavenumber = glm::length(glm::vec3(w)) / p.metres_per_unit; // 1/m
        const double speed2 = std::pow(rate.y * glm::length(glm::vec3(w)) * p.metres_per_unit, 2) / 3.0; // m^2/s^2 along the surface
        total += speed2;
        octave_speed2[k / per_octave] += speed2;
        octave_k[k / per_octave] += wavenumber / per_octave;
    }
    EXPECT_NEAR(std::sqrt(total), p.air_flow, 1e-6 * p.air_flow);
    EXPECT_NEAR(octave_k[0], 2 * M_PI / p.air_scale, 0.25 * 2 * M_PI / p.air_scale);
    for (int o = 1; o < kOctaves; ++o) {
        EXPECT_NEAR(std::sqrt(octave_speed2[o] / octave_speed2[o - 1]), std::pow(2.0, -1.0 / 3.0), 1e-6);
        EXPECT_GT(octave_k[o] / octave_k[o - 1], 1.4);
        EXPECT_LT(octave_k[o] / octave_k[o - 1], 2.8);
    }
}

} // namespace
} // namespace bubble
