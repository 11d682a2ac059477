// The surface flow's physics on the CPU reference: rest stays rest, volume is conserved,
// gravity drains the top, the projection meets its residual and keeps a rigid rotation, smooth
// fields stay smooth across patch edges, and checkpoints resume exactly.
#include "fluid/cpu_solver.h"
#include "fluid/device_limits.h"
#include "fluid/multigrid_schedule.h"
#include "fluid/state_fields.h"
#include "scene/gltf_writer.h"
#include "scene/input_error.h"

#include "support/fluid_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <cstdio>
#include <filesystem>
#include <tuple>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace bubble {
namespace {

using testing::forInterior;

std::unique_ptr<testing::FluidScene> load(const char* name, uint32_t n) { return testing::loadFluidScene(name, n); }

// Stam's incompressible model in scene units (1 m a unit), at the values it was tuned with: what
// these tests check (the chemomechanical film has its own, film_physics_test.cpp).
FluidParams stamParams() {
    FluidParams p;
    p.model = FilmModel::Stam;
    p.metres_per_unit = 1;
    p.viscosity = 2e-4;
    p.gravity = 1;
    return p;
}

FluidParams still(uint32_t n) {
    FluidParams p = stamParams();
    p.resolution = n;
    p.gravity = 0;
    p.buoyancy = 0;
    p.drainage = 0;
    p.viscosity = 0;
    p.thickness_diffusion = 0;
    return p;
}


StepInput stirAt(glm::vec3 where, glm::vec3 force) {
    StepInput in;
    in.splats.push_back({where, 0.5f, force});
    return in;
}

TEST(Fluid, ZeroVelocityLeavesEveryFieldUnchanged) {
    const auto s = load("cube.gltf", 16);
    CpuFluidSolver solver(s->grid, still(16));
    const FluidState before = solver.state();
    for (int i = 0; i < 10; ++i) {
        const StepReport r = solver.step({});
        EXPECT_EQ(r.pressure_cycles, 0);
    }
    const FluidState after = solver.state();
    forInterior(s->grid, [&](uint32_t i) {
        for (int k = 0; k < 4; ++k) ASSERT_NEAR(after.cells[i][k], before.cells[i][k], 1e-6f * std::max(1.0f, std::abs(before.cells[i][k])));
    });
}

TEST(Fluid, FilmVolumeIsConservedOver1000Steps) {
    const auto s = load("cube.gltf", 16);
    FluidParams p = stamParams();
    p.resolution = 16;
    p.drainage = 0.2; // strong drainage and stirring: the worst case for conservation
    CpuFluidSolver solver(s->grid, p);
    const double v0 = filmVolume(s->grid, solver.state().cells);
    for (int i = 0; i < 1000; ++i) solver.step(i % 100 < 20 ? stirAt({0.7f, 0.2f, 0.3f}, {0, 4, -3}) : StepInput{});
    const FluidState end = solver.state();
    const double v1 = filmVolume(s->grid, end.cells);
    EXPECT_NEAR(v1 / v0, 1.0, 1e-3);
    double hmin = 1e30;
    forInterior(s->grid, [&](uint32_t i) { hmin = std::min(hmin, double(end.cells[i].z)); });
    EXPECT_GE(hmin, 0.0);
}

// The field table's surfactant rides with the film: advected, smoothed and volume-corrected as
// thickness is, so in the divergence-free flow without drainage G / h keeps its initial value
// G0 / h_mean everywhere (film-physics.md, section 4), and its total is kept with the volume.
TEST(Fluid, SurfactantKeepsItsRatioToThicknessInTheStamFlow) {
    const auto s = load("bubble.gltf", 16);
    for (bool maccormack : {false, true}) {
        FluidParams p = stamParams();
        p.resolution = 16;
        p.drainage = 0;
        p.maccormack = maccormack;
        p.uniform_surfactant = false; // G0 h / h_mean
        CpuFluidSolver solver(s->grid, p);
        const FluidState start = solver.state();
        const double ratio = p.surfactant * s->grid.area / filmVolume(s->grid, start.cells);
        const double g0 = fieldIntegral(s->grid, start.cells, "surfactant");
        EXPECT_NEAR(g0 / s->grid.area, p.surfactant, 1e-6 * p.surfactant); // the mean is G0
        for (int i = 0; i < 300; ++i) solver.step(i % 50 < 20 ? stirAt({0.0f, 0.2f, 0.9f}, {3, 2, 0}) : StepInput{});
        const FluidState end = solver.state();
        const StateSlot g = stateSlot(stateField("surfactant"));
        double worst = 0;
        forInterior(s->grid, [&](uint32_t i) {
            const double h = end.cells[i].z, surfactant = end.cells[g.plane * s->grid.cellCount() + i][int(g.lane)];
            if (h > 1.0) worst = std::max(worst, std::abs(surfactant / h / ratio - 1.0));
        });
        EXPECT_LT(worst, 1e-4) << (maccormack ? "MacCormack" : "semi-Lagrangian");
        EXPECT_NEAR(fieldIntegral(s->grid, end.cells, "surfactant") / g0, filmVolume(s->grid, end.cells) / filmVolume(s->grid, start.cells), 1e-6);
        // The flow did move the film: thickness changed by far more than the ratio did.
        double moved = 0;
        forInterior(s->grid, [&](uint32_t i) { moved = std::max(moved, double(std::abs(end.cells[i].z - start.cells[i].z))); });
        EXPECT_GT(moved, 10.0);
    }
}

TEST(Fluid, GravityThinsTheTop) {
    const auto s = load("cube.gltf", 16);
    FluidParams p = stamParams();
    p.resolution = 16;
    p.drainage = 0.3;
    CpuFluidSolver solver(s->grid, p);
    auto caps = [&](const FluidState& st) {
        double top = 0, top_a = 0, bottom = 0, bottom_a = 0;
        forInterior(s->grid, [&](uint32_t i) {
            const double y = s->grid.cell_pos[i].y, a = s->grid.cell_pos[i].w, h = st.cells[i].z;
            if (y > 0.6) top += h * a, top_a += a;
            if (y < -0.6) bottom += h * a, bottom_a += a;
        });
        return std::pair{top / top_a, bottom / bottom_a};
    };
    const auto [top0, bottom0] = caps(solver.state());
    for (int i = 0; i < 150; ++i) solver.step({});
    const auto [top1, bottom1] = caps(solver.state());
    EXPECT_LT(top1, bottom1);
    EXPECT_LT(top1, top0);
    EXPECT_GT(bottom1, bottom0);
}

TEST(Fluid, DrainedFilmGathersIntoNoGridScaleSpike) {
    // The 54-patch bubble drained hard for 10 simulated seconds. Before the stratification,
    // 2 x 2 cells at the lowest point held 7% of the film (a spike of tenths of a millimetre);
    // now the lowest region thickens smoothly: no cell holds much more than its neighbours.
    const auto s = load("bubble.gltf", 16);
    FluidParams p = stamParams();
    p.resolution = 16;
    p.drainage = 0.2;
    p.gravity = 3.0;
    CpuFluidSolver solver(s->grid, p);
    const double v0 = filmVolume(s->grid, solver.state().cells);
    for (int i = 0; i < 600; ++i) solver.step({});
    const FluidState end = solver.state();
    std::vector<double> volumes;
    double hmax = 0, worst_ratio = 0;
    const int stride = int(s->grid.stride());
    forInterior(s->grid, [&](uint32_t i) {
        volumes.push_back(end.cells[i].z * s->grid.cell_pos[i].w);
        hmax = std::max(hmax, double(end.cells[i].z));
        for (int d : {-1, 1, -stride, stride}) // the interior neighbours and the ghosts, which hold theirs
            worst_ratio = std::max(worst_ratio, double(end.cells[i].z) / std::max(1e-3, double(end.cells[size_t(int(i) + d)].z)));
    });
    std::sort(volumes.rbegin(), volumes.rend());
    const double total = std::accumulate(volumes.begin(), volumes.end(), 0.0);
    const double top4 = volumes[0] + volumes[1] + volumes[2] + volumes[3];
    std::printf("thickest %.0f nm; the 4 fullest cells hold %.3f%% of the film; worst neighbour ratio %.2f\n", hmax,
                100 * top4 / total, worst_ratio);
    EXPECT_LT(top4 / total, 4.0 * 4.0 / double(volumes.size())); // at most 4x their share
    EXPECT_LT(worst_ratio, 1.5);
    EXPECT_NEAR(filmVolume(s->grid, end.cells) / v0, 1.0, 1e-3);
}

TEST(Fluid, SeedFaithfulModeCarriesThicknessPassively) {
    const auto s = load("cube.gltf", 16);
    FluidParams p = stamParams();
    p.resolution = 16;
    p.seed_faithful = true;
    p.thickness_diffusion = 0;
    CpuFluidSolver solver(s->grid, p);
    const FluidState before = solver.state();
    for (int i = 0; i < 20; ++i) solver.step({});
    // No stirring, no buoyancy, no drainage: nothing moves.
    const FluidState after = solver.state();
    forInterior(s->grid, [&](uint32_t i) { ASSERT_NEAR(after.cells[i].z, before.cells[i].z, 1e-3f); });
}

TEST(Fluid, ProjectionMeetsItsResidual) {
    const auto s = load("cube.gltf", 32);
    FluidParams p = still(32);
    p.residual = 1e-4;
    p.max_pressure_cycles = 100;
    CpuFluidSolver solver(s->grid, p);
    solver.runPass(FluidPass::Advect, stirAt({0.8f, 0.3f, 0.2f}, {0, 30, -20})); // and the forces
    solver.runPass(FluidPass::Project, {});
    const auto [before, after] = solver.divergenceBeforeAfter();
    ASSERT_GT(before, 0.0);
    // The projected fluxes' divergence is -N^2 r / sqrt(g): the residual, cell by cell.
    EXPECT_LT(after / before, 20 * p.residual) << before << " -> " << after;
}

// The multigrid V-cycle cuts the residual by a steady factor on every kind of surface: a
// closed one of few patches, one of many patches with valence-3 and -5 vertices (where SOR
// used to stall at 3%), a torus (its long thin patches are anisotropic, which point smoothers
// handle worst: about 0.55 per cycle) and an open film with walls. From a zero guess, about 0.3
// per cycle elsewhere.
class MultigridConvergence : public ::testing::TestWithParam<std::tuple<const char*, uint32_t, int>> {};

TEST_P(MultigridConvergence, EachCycleCutsTheResidualSteadily) {
    const auto [name, n, max_cycles] = GetParam();
    const auto s = load(name, n);
    EXPECT_EQ(s->grid.levels.back().n, 2u); // coarsened to two cells a patch side
    FluidParams p = still(n);
    p.residual = 1e-3;
    p.max_pressure_cycles = 20;
    CpuFluidSolver solver(s->grid, p);
    const glm::vec3 centre(s->grid.cell_pos[s->grid.index(0, int(n / 2), int(n / 2))]); // of patch 0
    const StepInput stir = stirAt(centre, {0, 30, -20});
    const StepReport r = solver.step(stir);
    std::printf("%s at %u: %d cycles to %.2e\n", name, n, r.pressure_cycles, r.residual);
    EXPECT_LE(r.residual, p.residual);
    EXPECT_LE(r.pressure_cycles, max_cycles);
}

INSTANTIATE_TEST_SUITE_P(Scenes, MultigridConvergence,
                         ::testing::Values(std::make_tuple("cube.gltf", 64u, 6), std::make_tuple("bubble.gltf", 32u, 6),
                                           std::make_tuple("torus.gltf", 32u, 12),
                                           std::make_tuple("ring_film.gltf", 48u, 6),
                                           std::make_tuple("cube.gltf", 50u, 7))); // 50, 25, 13, 7, 4, 2, 1

// A velocity field of the surface's rotation about the y axis, in each patch's frame.
void setRotation(const FluidGrid& g, FluidState& st) {
    forInterior(g, [&](uint32_t i) {
        const glm::vec3 p(g.cell_pos[i]);
        const glm::vec3 w = glm::cross(glm::vec3(0, 1, 0), p);
        const glm::vec4 inv = g.cell_inv[i];
        const float w1 = glm::dot(w, glm::vec3(g.cell_pu[i])), w2 = glm::dot(w, glm::vec3(g.cell_pv[i]));
        st.cells[i].x = inv.x * w1 + inv.y * w2;
        st.cells[i].y = inv.y * w1 + inv.z * w2;
    });
}

// Transport that keeps detail: the initial thickness carried once around the round bubble by a
// rigid rotation about y (no viscosity, diffusion or forces, so the exact answer is the start)
// keeps at least 80% of its mean gradient with MacCormack's scheme, and the rotation's kinetic
// energy after 5 s is reported for both schemes (it is an exact steady flow of the inviscid
// equations: what it loses, the scheme took).
TEST(Fluid, MacCormackCarriesThicknessOnceAroundKeepingItsGradient) {
    const auto s = load("bubble.gltf", 32);
    constexpr int kSteps = 240;
    double kept[2] = {};
    for (bool maccormack : {false, true}) {
        FluidParams p = still(32);
        p.maccormack = maccormack;
        p.dt = 2.0 * M_PI / kSteps; // one turn at 1 rad/s
        CpuFluidSolver solver(s->grid, p);
        FluidState start = solver.state();
        setRotation(s->grid, start);
        solver.setState(start);
        const FilmFigures before = filmFigures(s->grid, p, start.cells);
        double energy_5s = 0;
        for (int i = 0; i < kSteps; ++i) {
            solver.step({});
            if (i + 1 == int(std::lround(5.0 / p.dt))) energy_5s = filmFigures(s->grid, p, solver.state().cells).kinetic_energy_j;
        }
        const FluidState end = solver.state();
        double l1 = 0, norm = 0;
        forInterior(s->grid, [&](uint32_t i) {
            l1 += std::abs(double(end.cells[i].z) - start.cells[i].z) * s->grid.cell_pos[i].w;
            norm += std::abs(double(start.cells[i].z)) * s->grid.cell_pos[i].w;
        });
        kept[maccormack] = filmPattern(s->grid, p, end.cells).thickness_gradient_nm_per_mm /
                           filmPattern(s->grid, p, start.cells).thickness_gradient_nm_per_mm;
        std::printf("%s: %.1f%% of the mean thickness gradient kept after one turn, L1 error %.2e, kinetic energy after 5 s "
                    "%.4f of the start\n",
                    maccormack ? "MacCormack" : "semi-Lagrangian", 100 * kept[maccormack], l1 / norm,
                    energy_5s / before.kinetic_energy_j);
    }
    EXPECT_GE(kept[1], 0.8);
    EXPECT_GT(kept[1], kept[0]);
}

// The implicit diffusion's Chebyshev sweeps stop within their bound: against a solve a million
// times tighter, what is left of the diffusion's own change is under Chebyshev's bound for the
// measured radius and the sweeps taken, and that is under the tolerance (1e-3 in Stam's model
// with its viscosity raised to 2e-3; the default for the film on the 54-patch bubble and the
// cube at 64, which weights for Gershgorin's bound, 0.99 there, could not meet in 12 sweeps).
// Weights for a radius below the sweep's own would leave more than the bound.
TEST(Fluid, DiffusionSweepsMeetTheirBound) {
    struct Case {
        const char* scene;
        uint32_t n;
        bool stam;
    };
    for (const Case& c : {Case{"cube.gltf", 32, true}, Case{"cube.gltf", 64, true}, Case{"bubble.gltf", 32, false},
                          Case{"cube.gltf", 64, false}}) {
        const auto s = load(c.scene, c.n);
        FluidParams p;
        if (c.stam) {
            p = still(c.n);
            p.viscosity = 2e-3; // stiff: several sweeps even at 32
            p.thickness_diffusion = 1e-3 * p.metres_per_unit * p.metres_per_unit; // 1e-3 scene units^2/s
            p.diffusion_tolerance = 1e-3;
        }
        p.resolution = c.n;
        FluidParams tight = p;
        tight.diffusion_tolerance = 1e-9;
        tight.max_diffusion_sweeps = 400;
        const int sweeps = int(diffusionWeights(s->grid, p).size());
        ASSERT_LT(sweeps, int(diffusionWeights(s->grid, tight).size()));
        const double bound = chebyshevErrorBound(diffusionRadius(s->grid, p), sweeps);
        EXPECT_LE(bound, p.diffusion_tolerance) << c.scene << " " << c.n;
        CpuFluidSolver a(s->grid, p), b(s->grid, tight);
        FluidState start = a.state();
        setRotation(s->grid, start);
        a.setState(start);
        b.setState(start);
        a.runPass(FluidPass::Diffuse, {});
        b.runPass(FluidPass::Diffuse, {});
        const FluidState x = a.state(), reference = b.state();
        double error = 0, change = 0;
        forInterior(s->grid, [&](uint32_t i) {
            const glm::vec4 e = x.cells[i] - reference.cells[i], d = reference.cells[i] - start.cells[i];
            error += glm::dot(e, e);
            change += glm::dot(d, d);
        });
        ASSERT_GT(change, 0.0);
        std::printf("%s at %u: %d sweeps at radius %.4f leave %.2e of the change (bound %.2e)\n", c.scene, c.n, sweeps,
                    diffusionRadius(s->grid, p), std::sqrt(error / change), bound);
        // Lanczos' radius approaches the sweep's from inside: the bound holds to a few percent.
        EXPECT_LT(std::sqrt(error / change), 1.05 * bound) << c.scene << " " << c.n;
    }
}

// The measured radius of the diffusion's Jacobi sweep J = (I + C D)^-1 C N (A = D - N, C the
// cells' kappa dt N^2 / sqrt g) between two closed forms: at least the Rayleigh quotient of a
// uniform h (A 1 = 0, so it is sum D / sum (D + C^-1)), at most max c d / (1 + c d) (A is
// positive semi-definite), the bound a moving grid's weights take. Gershgorin's bound is past 1
// on the bubble.
TEST(Fluid, DiffusionSweepRadiusLiesBetweenClosedFormBounds) {
    for (auto [scene, n] : {std::pair{"bubble.gltf", 32u}, std::pair{"cube.gltf", 64u}, std::pair{"torus.gltf", 32u},
                            std::pair{"ring_film.gltf", 48u}}) {
        const auto s = load(scene, n);
        const double kappa_dt = 1e-3;
        double diagonal = 0, shifted = 0, upper = 0;
        forInterior(s->grid, [&](uint32_t i) {
            const double d = 1.0 / s->grid.coef[i].w, c = kappa_dt * double(n) * n / s->grid.cell_pos[i].w;
            diagonal += d;
            shifted += d + 1.0 / c;
            upper = std::max(upper, c * d / (1.0 + c * d));
        });
        const double rho = diffusionSweepRadius(s->grid, kappa_dt), lower = diagonal / shifted;
        std::printf("%s at %u: %.5f <= %.5f <= %.5f\n", scene, n, lower, rho, upper);
        EXPECT_DOUBLE_EQ(diffusionSweepRadiusBound(s->grid, kappa_dt), upper) << scene; // what a moving grid takes
        EXPECT_GE(rho, lower - 1e-4) << scene;
        EXPECT_LE(rho, upper + 1e-4) << scene;
        EXPECT_LT(upper - lower, 0.1) << scene; // the bounds mean something
    }
}

TEST(Fluid, ProjectionKeepsARigidRotationOfARoundBubble) {
    const auto s = load("bubble.gltf", 32);
    CpuFluidSolver solver(s->grid, still(32));
    FluidState st = solver.state();
    setRotation(s->grid, st);
    solver.setState(st);
    solver.runPass(FluidPass::Project, {});
    const FluidState after = solver.state();
    double change = 0, norm = 0;
    forInterior(s->grid, [&](uint32_t i) {
        const glm::vec2 a(st.cells[i]), b(after.cells[i]);
        change += glm::dot(a - b, a - b);
        norm += glm::dot(a, a);
    });
    EXPECT_LT(std::sqrt(change / norm), 0.03); // a Killing field is divergence-free
}

// Largest jump between a cell and its neighbour across the patch edge, against the largest
// jump between neighbours inside patches.
std::pair<double, double> jumps(const FluidGrid& g, const FluidState& st) {
    double inside = 0, across = 0;
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < int(g.n); ++y)
            for (int x = 0; x < int(g.n); ++x) {
                const float h = st.cells[g.index(int(p), x, y)].z;
                const float r = st.cells[g.index(int(p), x + 1, y)].z, t = st.cells[g.index(int(p), x, y + 1)].z;
                const double jr = std::abs(h - r), jt = std::abs(h - t);
                (x + 1 == int(g.n) ? across : inside) = std::max(x + 1 == int(g.n) ? across : inside, jr);
                (y + 1 == int(g.n) ? across : inside) = std::max(y + 1 == int(g.n) ? across : inside, jt);
            }
    return {inside, across};
}

class SmoothAcrossEdges : public ::testing::TestWithParam<const char*> {};

TEST_P(SmoothAcrossEdges, NoSeamAfterAdvection) {
    const auto s = load(GetParam(), 16);
    FluidParams p = still(16);
    CpuFluidSolver solver(s->grid, p);
    FluidState st = solver.state();
    forInterior(s->grid, [&](uint32_t i) {
        const glm::vec3 w(s->grid.cell_pos[i]);
        st.cells[i].z = 500.0f + 200.0f * w.x + 100.0f * w.z; // smooth in space
    });
    setRotation(s->grid, st);
    solver.setState(st);
    for (int i = 0; i < 20; ++i) solver.step({});
    const FluidState end = solver.state(); // ghosts filled: (x + 1 == N) reads the neighbour
    const auto [inside, across] = jumps(s->grid, end);
    EXPECT_LT(across, 2.0 * inside) << "inside " << inside << ", across " << across;
}

INSTANTIATE_TEST_SUITE_P(Scenes, SmoothAcrossEdges, ::testing::Values("cube.gltf", "torus.gltf"));

TEST(Fluid, MacCormackKeepsBandsSharperWithoutNewExtrema) {
    const auto s = load("cube.gltf", 32);
    auto run = [&](bool maccormack) {
        FluidParams p = still(32);
        p.maccormack = maccormack;
        CpuFluidSolver solver(s->grid, p);
        FluidState st = solver.state();
        forInterior(s->grid, [&](uint32_t i) {
            st.cells[i].w = std::sin(8.0f * s->grid.cell_pos[i].x) > 0 ? 1.0f : 0.0f; // sharp bands of surfactant
        });
        setRotation(s->grid, st);
        solver.setState(st);
        for (int i = 0; i < 90; ++i) solver.step({});
        const FluidState end = solver.state();
        double lo = 1e30, hi = -1e30, variation = 0;
        forInterior(s->grid, [&](uint32_t i) {
            lo = std::min(lo, double(end.cells[i].w));
            hi = std::max(hi, double(end.cells[i].w));
            variation += std::abs(end.cells[i].w - end.cells[i + 1].w); // total variation along u
        });
        return std::tuple{lo, hi, variation};
    };
    const auto [lo_sl, hi_sl, tv_sl] = run(false);
    const auto [lo_mc, hi_mc, tv_mc] = run(true);
    EXPECT_GE(lo_mc, -1e-6);
    EXPECT_LE(hi_mc, 1.0 + 1e-6);
    std::printf("total variation: semi-Lagrangian %.1f, MacCormack %.1f\n", tv_sl, tv_mc);
    EXPECT_GT(tv_mc, 1.08 * tv_sl) << "semi-Lagrangian " << tv_sl << ", MacCormack " << tv_mc;
    (void)lo_sl;
    (void)hi_sl;
}

class Checkpoints : public ::testing::Test {
protected:
    std::string path(const char* name) {
        auto p = std::filesystem::temp_directory_path() / ("bubble_" + std::to_string(::getpid()) + "_" + name);
        files_.push_back(p);
        return p.string();
    }
    void TearDown() override {
        for (const auto& f : files_) std::filesystem::remove(f);
    }
    std::vector<std::filesystem::path> files_;
};

// A flat disc of `valence` quads around one vertex: the thinnest wedges a Catmull-Clark
// patch can have at that valence.
SubdivisionSurface disc(int valence) {
    PolygonSoup soup;
    soup.positions.push_back({0, 0, 0});
    for (int k = 0; k < valence; ++k) {
        const double a = 2 * M_PI * k / valence;
        soup.positions.push_back({0.6 * std::cos(a), 0.6 * std::sin(a), 0});
    }
    for (int k = 0; k < valence; ++k) {
        const double a = 2 * M_PI * (k + 0.5) / valence;
        soup.positions.push_back({std::cos(a), std::sin(a), 0});
    }
    for (int k = 0; k < valence; ++k)
        soup.faces.push_back({{0, uint32_t(1 + k), uint32_t(1 + valence + k), uint32_t(1 + (k + 1) % valence)}, false});
    return buildSubdivisionSurface(soup, "disc");
}

TEST(Fluid, PressureSolveConvergesAtAnyValence) {
    // Before the coarsest level kept two cells a patch side, valence 16 diverged (residual
    // 2-17 after 20 cycles) and valence 32 went non-finite. Convergence still slows with the
    // valence: from 24 on, the first stirred steps may end at the cycle cap above the
    // tolerance (1e-2 to 3e-2), but never diverge, and meet it after a few steps.
    for (int valence : {3, 5, 8, 12, 16, 24, 32}) {
        const SubdivisionSurface surface = disc(valence);
        const FluidGrid grid = buildFluidGrid(surface, 16);
        FluidParams p = stamParams();
        p.resolution = 16;
        CpuFluidSolver solver(grid, p);
        int cycles = 0;
        for (int step = 0; step < 6; ++step) {
            const StepReport r = solver.step(stirAt(glm::vec3(0.3f, 0.1f, 0.0f), glm::vec3(0.0f, 2.0f, 0.0f)));
            const bool must_meet = valence <= 16 || step == 5;
            EXPECT_LE(r.residual, must_meet ? p.residual : 0.05) << "valence " << valence << ", step " << step;
            cycles += r.pressure_cycles;
        }
        const auto [before, after] = solver.divergenceBeforeAfter();
        EXPECT_LT(after, 1e-2 * before) << "valence " << valence;
        size_t nonfinite = 0;
        for (const glm::vec4& c : solver.state().cells) nonfinite += !std::isfinite(c.x + c.y + c.z + c.w);
        EXPECT_EQ(nonfinite, 0u) << "valence " << valence;
        std::printf("valence %d: %.1f cycles a step, divergence %.2g of before\n", valence, cycles / 6.0, after / before);
    }
}

TEST(Fluid, MoreSplatsThanAStepTakesAreAnErrorNotDropped) {
    const auto s = load("cube.gltf", 16);
    CpuFluidSolver solver(s->grid, still(16));
    StepInput input;
    for (int k = 0; k <= BUBBLE_FLUID_MAX_SPLATS; ++k) input.splats.push_back({glm::vec3(0.5f), 0.3f, glm::vec3(1.0f)});
    EXPECT_THROW(solver.step(input), std::invalid_argument);
}

TEST(DeviceLimits, NamesTheLimitAndWhatFits) {
    VkPhysicalDeviceLimits limits{};
    limits.maxTexelBufferElements = 1u << 27; // NVIDIA's
    limits.maxStorageBufferRange = 1u << 31;
    limits.maxComputeWorkGroupCount[0] = limits.maxComputeWorkGroupCount[2] = 65535;
    limits.maxComputeWorkGroupInvocations = 1024;
    limits.maxComputeWorkGroupSize[0] = limits.maxComputeWorkGroupSize[1] = 1024;
    EXPECT_NO_THROW(requireFluidDeviceLimits(limits, "a GPU", 54, 256));
    // 10k patches at 128 cells a side: 169M cells at the finest level alone.
    try {
        requireFluidDeviceLimits(limits, "a GPU", 10000, 128);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("needs maxTexelBufferElements of"), std::string::npos) << what;
        EXPECT_NE(what.find("a GPU has 134217728"), std::string::npos) << what;
        EXPECT_NE(what.find("(--resolution 96 fits)"), std::string::npos) << what;
    }
    EXPECT_EQ(fluidCellsAllLevels(6, 4), 6u * (36 + 16)); // 4 and 2 cells a side, each with its ghost ring
    const auto cube = load("cube.gltf", 32);
    EXPECT_EQ(fluidCellsAllLevels(6, 32), cube->grid.allLevelsCellCount()); // the grid's own level chain
    EXPECT_THROW(requireFluidDeviceLimits(limits, "a GPU", 70000, 16), InputError); // workgroups in z: one a patch
}

TEST(Fluid, PressureSolveScalesToThousandsOfPatches) {
    // A torus of 64 x 32 = 2048 patches: with plain Jacobi sweeps on the coarsest level (at most
    // 511 of them, one cell at a time across the surface) the solve ran into the cycle cap of 20
    // and took 4 s a step on lavapipe; Chebyshev-accelerated sweeps converged in 2-3 cycles, and
    // with the aggregate level below the patches' levels (one unknown a patch, whose sweeps do
    // not grow as fast with the patch count) the solve takes 3-4.
    const PolygonSoup soup = makeTorusSoup(64, 32);
    const SubdivisionSurface surface = buildSubdivisionSurface(soup, "torus 64 x 32");
    ASSERT_EQ(surface.limit.patchCount(), 2048);
    const FluidGrid grid = buildFluidGrid(surface, 16);
    EXPECT_GT(grid.coarse_rho, 0.9); // the smoothest coarse error spans the whole torus
    FluidParams p = stamParams();
    p.resolution = 16;
    CpuFluidSolver solver(grid, p);
    int cycles = 0;
    for (int step = 0; step < 4; ++step) {
        const StepReport r = solver.step({});
        EXPECT_LE(r.residual, p.residual) << "step " << step;
        cycles += r.pressure_cycles;
    }
    std::printf("2048 patches: %.2f cycles a step, %u coarse sweeps (rho %.4f)\n", cycles / 4.0, grid.coarse_sweeps, grid.coarse_rho);
    EXPECT_LE(cycles, 4 * 4);
}

// Below a patches' coarsest level of many cells, one unknown a patch with the Galerkin operator
// P^T A P of Stam's Laplacian: symmetric, each row summing to zero on a closed surface (the
// constant is its null mode, as the finer levels'), positive on the diagonal; the small meshes
// keep their levels as they were.
TEST(Fluid, ManyPatchesGetAnAggregateLevelWithTheGalerkinOperator) {
    EXPECT_TRUE(load("cube.gltf", 16)->grid.aggregate_levels.empty());
    EXPECT_TRUE(load("bubble.gltf", 16)->grid.aggregate_levels.empty());
    const PolygonSoup soup = makeTorusSoup(32, 24);
    const FluidGrid grid = buildFluidGrid(buildSubdivisionSurface(soup, "torus 32 x 24"), 16);
    ASSERT_EQ(grid.aggregate_levels.size(), 1u);
    const FluidGrid::AggregateLevel& level = grid.aggregate_levels[0];
    EXPECT_EQ(level.rows, 768u);
    EXPECT_EQ(level.base, grid.allLevelsCellCount()); // its unknowns follow every level's cells
    EXPECT_EQ(grid.multigridLevelCount(), int(grid.levels.size()) + 1);
    const uint32_t* w = grid.aggregates.data();
    auto field = [&](uint32_t f) { return w[f]; }; // level 0's header
    auto value = [&](uint32_t e) { return gpu::uintBitsToFloat(w[field(gpu::kAggregateValues) + e]); };
    std::map<std::pair<uint32_t, uint32_t>, float> entries;
    double largest = 0;
    for (uint32_t r = 0; r < level.rows; ++r) {
        double sum = 0;
        for (uint32_t e = w[field(gpu::kAggregateRowStart) + r]; e < w[field(gpu::kAggregateRowStart) + r + 1]; ++e) {
            const uint32_t column = w[field(gpu::kAggregateColumns) + e];
            entries[{level.base + r, column}] = value(e);
            sum += value(e);
        }
        const float diagonal = value(w[field(gpu::kAggregateDiagonal) + r]);
        EXPECT_GT(diagonal, 0.0f) << r;
        largest = std::max(largest, double(diagonal));
        EXPECT_NEAR(sum, 0.0, 1e-5 * diagonal) << r;
    }
    for (const auto& [at, v] : entries) {
        const auto mirror = entries.find({at.second, at.first});
        ASSERT_NE(mirror, entries.end());
        EXPECT_NEAR(v, mirror->second, 1e-5 * largest);
    }
}

TEST(Fluid, VCycleScheduleIsOneTableWithAContiguousCoarsePart) {
    const auto cube = load("cube.gltf", 32);
    const FluidGrid& grid = cube->grid;
    const int levels = int(grid.levels.size());
    ASSERT_EQ(levels, 5); // 32, 16, 8, 4, 2
    for (int coarse = 1; coarse <= levels; ++coarse) {
        const MultigridSchedule schedule = buildMultigridSchedule(grid, coarse);
        const auto& stages = schedule.stages;
        // Two sweeps on the grid, restriction and sweep on each coarser level but the coarsest,
        // its solve, and prolongation and sweep back up, two more sweeps on the finest two.
        ASSERT_EQ(stages.size(), 2 + 2 * size_t(levels - 1) - 1 + grid.coarse_sweeps + 2 * size_t(levels - 1) + 4) << coarse;
        for (size_t k = 0; k < stages.size(); ++k) {
            const bool inside = k >= schedule.coarse_first && k < schedule.coarse_first + schedule.coarse_count;
            EXPECT_EQ(inside, int(stages[k].level) >= coarse) << "stage " << k << ", coarse part from level " << coarse;
        }
        // Every stage reads what the one before wrote, and the cycle ends where it began (a).
        for (size_t k = 1; k < stages.size(); ++k)
            EXPECT_NE(stages[k].flags & gpu::kStageFlipped, stages[k - 1].flags & gpu::kStageFlipped) << k;
        EXPECT_EQ(stages.front().flags & gpu::kStageFlipped, 0u);
        EXPECT_NE(stages.back().flags & gpu::kStageFlipped, 0u);
    }
    // The coarsest solve: Chebyshev weights by the recurrence, the first blending with zero.
    const MultigridSchedule schedule = buildMultigridSchedule(grid, levels - 1);
    double weight = 1.0;
    uint32_t sweep = 0;
    for (const gpu::MultigridStage& stage : schedule.stages) {
        if (stage.kind != gpu::kMultigridSmooth || int(stage.level) != levels - 1) {
            EXPECT_EQ(stage.weight, 0.0f);
            continue;
        }
        weight = chebyshevWeight(grid.coarse_rho, sweep + 2, weight);
        EXPECT_FLOAT_EQ(stage.weight, float(weight)) << sweep;
        EXPECT_EQ((stage.flags & gpu::kStageOlderIsZero) != 0, sweep == 0);
        ++sweep;
    }
    EXPECT_EQ(sweep, grid.coarse_sweeps);
}

TEST_F(Checkpoints, ResumingGivesTheSameStateAsRunningStraightThrough) {
    const auto s = load("cube.gltf", 16);
    FluidParams p;
    p.resolution = 16;
    const CheckpointInfo info = checkpointInfo(s->grid, p);
    CpuFluidSolver straight(s->grid, p);
    for (int i = 0; i < 20; ++i) straight.step({});
    CpuFluidSolver first(s->grid, p);
    for (int i = 0; i < 10; ++i) first.step({});
    saveFluidState(path("half.bin"), first.state(), info);
    CpuFluidSolver second(s->grid, p);
    second.setState(loadFluidState(path("half.bin"), info));
    for (int i = 0; i < 10; ++i) second.step({});
    const FluidState a = straight.state(), b = second.state();
    EXPECT_EQ(b.steps, 20u);
    EXPECT_EQ(0, std::memcmp(a.cells.data(), b.cells.data(), a.cells.size() * sizeof(glm::vec4)));
}

TEST_F(Checkpoints, BrokenFilesAreClearErrors) {
    const auto s = load("cube.gltf", 16);
    const CheckpointInfo info = checkpointInfo(s->grid, still(16));
    CpuFluidSolver solver(s->grid, still(16));
    const std::string good = path("good.bin");
    saveFluidState(good, solver.state(), info);
    auto expectError = [&](const std::string& file, const std::string& fragment, const CheckpointInfo& want) {
        try {
            loadFluidState(file, want);
            ADD_FAILURE() << "no error for " << fragment;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    expectError(path("missing.bin"), "missing.bin: no such file", info);
    CheckpointInfo finer = info;
    finer.resolution = 32;
    expectError(good, "checkpoint is for 6 patches at 16 cells, the scene has 6 patches at 32", finer);
    // The same mesh scaled: same patches and cells, other geometry.
    CheckpointInfo scaled = info;
    scaled.geometry_fingerprint ^= 1;
    scaled.film_area *= 4;
    expectError(good, "written for other geometry (film area ", scaled);
    CheckpointInfo thicker = info;
    thicker.physics.viscosity = 1e-3;
    expectError(good, "written with --viscosity 0, this run has 0.001", thicker);
    CheckpointInfo reseeded = info;
    reseeded.seed = 7;
    expectError(good, "written with --seed 1, this run has 7", reseeded);
    std::string bytes;
    {
        std::ifstream in(good, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto variant = [&](const char* name, std::string data) {
        const std::string f = path(name);
        std::ofstream(f, std::ios::binary) << data;
        return f;
    };
    expectError(variant("truncated.bin", bytes.substr(0, bytes.size() / 2)), "truncated", info);
    std::string flipped = bytes;
    flipped[flipped.size() - 100] ^= 0x40;
    expectError(variant("flipped.bin", flipped), "checksum", info);
    // A flipped bit in the header (here: the film volume's exponent) is caught as well.
    for (size_t byte : {size_t(48), size_t(63), size_t(100)}) {
        std::string header_flip = bytes;
        header_flip[byte] ^= 0x10;
        expectError(variant("header_flip.bin", header_flip), "checksum", info);
    }
    expectError(variant("text.bin", "hello, not a checkpoint"), "not a bubble flow checkpoint", info);
    std::string version = bytes;
    version[8] = 8;
    expectError(variant("version.bin", version), "checkpoint version 8", info);
}

} // namespace
} // namespace bubble

namespace bubble {
namespace {

// The cage moved to another shape (stretched, sheared, rippled), same topology.
std::vector<glm::dvec3> reshaped(const std::vector<glm::dvec3>& cage) {
    std::vector<glm::dvec3> out = cage;
    for (glm::dvec3& p : out) p = glm::dvec3(1.3 * p.x + 0.2 * p.y, p.y + 0.1 * std::sin(3.0 * p.x), 0.9 * p.z);
    return out;
}

template <typename T> bool same(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool sameTopology(const FluidTopology& a, const FluidTopology& b) {
    bool levels = a.levels.size() == b.levels.size();
    for (size_t l = 0; levels && l < a.levels.size(); ++l)
        levels = a.levels[l].n == b.levels[l].n && a.levels[l].base == b.levels[l].base && a.levels[l].ghost_first == b.levels[l].ghost_first;
    return a.n == b.n && a.patches == b.patches && levels && same(a.edges, b.edges) && same(a.ghosts, b.ghosts) &&
           same(a.sources, b.sources) && a.aggregate_levels.size() == b.aggregate_levels.size();
}

// A grid's geometry made again from its moved surface is the geometry a grid built on that
// surface has, to the bit, over the topology it keeps; on a mesh with an aggregate level too.
TEST(FluidGrid, GeometryRebuiltFromAMovedSurfaceOverTheSameTopology) {
    struct Case {
        std::string name;
        SubdivisionSurface surface;
    };
    std::vector<Case> cases;
    cases.push_back({"cube", loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf")});
    cases.push_back({"bubble", loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/bubble.gltf")});
    cases.push_back({"torus 32 x 24", buildSubdivisionSurface(makeTorusSoup(32, 24), "torus 32 x 24")});
    for (Case& c : cases) {
        FluidGrid grid = buildFluidGrid(c.surface, 16);
        const FluidTopology before = grid;
        const std::vector<glm::vec4> before_pos = grid.cell_pos;
        c.surface.limit.setCagePositions(reshaped(c.surface.limit.cagePositions()));
        const auto start = std::chrono::steady_clock::now();
        rebuildFluidGeometry(grid, c.surface);
        const double rebuild_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        const auto fresh_start = std::chrono::steady_clock::now();
        const FluidGrid fresh = buildFluidGrid(c.surface, 16);
        const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - fresh_start).count();
        std::printf("%s at 16: geometry rebuilt in %.1f ms, the whole grid built in %.1f ms\n", c.name.c_str(), rebuild_ms, build_ms);
        EXPECT_TRUE(sameTopology(grid, before)) << c.name;
        EXPECT_TRUE(sameTopology(grid, fresh)) << c.name;
        EXPECT_FALSE(same(grid.cell_pos, before_pos)) << c.name << ": the shape changed";
        for (const auto& [what, mine, theirs] : {std::tuple{"cell_pos", &grid.cell_pos, &fresh.cell_pos},
                                                 std::tuple{"cell_inv", &grid.cell_inv, &fresh.cell_inv},
                                                 std::tuple{"cell_pu", &grid.cell_pu, &fresh.cell_pu},
                                                 std::tuple{"face_u", &grid.face_u, &fresh.face_u},
                                                 std::tuple{"face_v", &grid.face_v, &fresh.face_v},
                                                 std::tuple{"coef", &grid.coef, &fresh.coef},
                                                 std::tuple{"laplacian_operator", &grid.laplacian_operator, &fresh.laplacian_operator}})
            EXPECT_TRUE(same(*mine, *theirs)) << c.name << ": " << what;
        EXPECT_TRUE(same(grid.aggregates, fresh.aggregates)) << c.name << ": the aggregate operator's entries";
        EXPECT_EQ(grid.area, fresh.area) << c.name;
        EXPECT_EQ(grid.coarse_sweeps, fresh.coarse_sweeps) << c.name;
        EXPECT_EQ(grid.coarse_rho, fresh.coarse_rho) << c.name;
    }
}

// A solver whose grid's geometry changed steps as one made on the new geometry does, from the
// same state (the CPU reference; the GPU's is in fluid_gpu_test.cpp).
TEST(FluidGrid, ASolverFollowsItsGridsNewGeometry) {
    auto scene = testing::loadFluidScene("bubble.gltf", 16);
    FluidParams params;
    params.resolution = 16;
    CpuFluidSolver moving(scene->grid, params);
    for (int i = 0; i < 3; ++i) moving.step({});
    FluidState state = moving.state();
    state.coarse_film_coefficients.clear(); // the coarser levels' film coefficients belong to the old shape
    scene->surface.limit.setCagePositions(reshaped(scene->surface.limit.cagePositions()));
    rebuildFluidGeometry(scene->grid, scene->surface);
    moving.geometryChanged();
    moving.setState(state);
    const FluidGrid fresh_grid = buildFluidGrid(scene->surface, 16);
    CpuFluidSolver fresh(fresh_grid, params);
    fresh.setState(state);
    for (int i = 0; i < 3; ++i) {
        const StepReport a = moving.step({}), b = fresh.step({});
        EXPECT_EQ(a.pressure_cycles, b.pressure_cycles) << "step " << i;
    }
    const std::vector<glm::vec4> a = moving.state().cells, b = fresh.state().cells;
    float worst = 0;
    for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
    EXPECT_TRUE(same(a, b)) << "largest difference " << worst;
}

} // namespace
} // namespace bubble
