// The burst on the CPU reference: the hole's front against the closed form on a round bubble,
// its roundness across patch edges and extraordinary corners, the liquid kept between film
// and rim, and the end of the film at the predicted time.
#include "burst/burst_clock.h"
#include "burst/cpu_burst.h"
#include "support/fluid_scene.h"


#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace bubble {
namespace {

using testing::forInterior;
using testing::loadFluidScene;

constexpr float kThicknessNm = 500.0f;
constexpr float kSurfactant = 2e-7f;

// A film of one thickness and surfactant everywhere (ghosts too).
std::vector<glm::vec4> uniformFilm(const FluidGrid& grid, float h = kThicknessNm) {
    return std::vector<glm::vec4>(grid.cellCount(), glm::vec4(0.0f, 0.0f, h, kSurfactant));
}

struct Sphere {
    glm::dvec3 centre{0};
    double radius = 0, spread = 0; // mean radius, and max |r - mean| / mean
};
Sphere fitSphere(const FluidGrid& grid) {
    Sphere s;
    double count = 0;
    forInterior(grid, [&](uint32_t i) { s.centre += glm::dvec3(glm::vec3(grid.cell_pos[i])), count += 1; });
    s.centre /= count;
    forInterior(grid, [&](uint32_t i) { s.radius += glm::length(glm::dvec3(glm::vec3(grid.cell_pos[i])) - s.centre) / count; });
    forInterior(grid, [&](uint32_t i) {
        s.spread = std::max(s.spread, std::abs(glm::length(glm::dvec3(glm::vec3(grid.cell_pos[i])) - s.centre) / s.radius - 1));
    });
    return s;
}

// The shipped bubble made exactly round: its cells' centres moved radially onto the sphere of
// their mean radius (its limit surface dips 4% between the cage's vertices), so geodesic
// distance has its closed form while the patches, their edges and the extraordinary corners
// (valence 3 at the cage's cube corners) stay those of the real grid.
std::unique_ptr<testing::FluidScene> roundBubble(uint32_t n) {
    auto scene = loadFluidScene("bubble.gltf", n);
    const Sphere s = fitSphere(scene->grid);
    forInterior(scene->grid, [&](uint32_t i) {
        glm::vec4& c = scene->grid.cell_pos[i];
        const glm::dvec3 p = s.centre + s.radius * glm::normalize(glm::dvec3(glm::vec3(c)) - s.centre);
        c = glm::vec4(glm::vec3(p), c.w);
    });
    return scene;
}

double geodesic(const Sphere& s, glm::dvec3 a, glm::dvec3 b) {
    const double c = glm::dot(glm::normalize(a - s.centre), glm::normalize(b - s.centre));
    return s.radius * std::acos(std::clamp(c, -1.0, 1.0));
}

struct Burst {
    std::unique_ptr<testing::FluidScene> scene;
    FluidParams fluid;
    std::vector<glm::vec4> film;
    std::unique_ptr<CpuBurstEngine> engine;
    std::unique_ptr<BurstClock> clock;
    gpu::BurstPush poke{};

    Burst(std::unique_ptr<testing::FluidScene> s, glm::dvec3 at) : scene(std::move(s)) {
        fluid.metres_per_unit = 0.042;
        film = uniformFilm(scene->grid);
        engine = std::make_unique<CpuBurstEngine>(scene->grid, film);
        clock = std::make_unique<BurstClock>(scene->grid, fluid, BurstParams{});
        clock->start(film, 0.0);
        poke = clock->pokePush(at);
        EXPECT_GT(engine->seed(poke), 0u);
    }
    void run(double seconds) {
        for (const gpu::BurstPush& p : clock->advance(seconds)) engine->subStep(p);
    }
    double speed() const { return burstRimSpeed(poke, film[0]); } // scene units / s
    double cellSize() const { return std::sqrt(scene->grid.area / double(scene->grid.interiorCount())); }
};

TEST(Burst, TaylorCulickSpeedOfTheFilm) {
    // sqrt(2 sigma / (rho h)) with sigma = 0.0728 - RT G: 17.0 m/s at 500 nm.
    gpu::BurstPush p{};
    p.tension = 0.0728f, p.rt = float(8.314 * 298.15), p.metres_per_unit = 1.0f;
    const double sigma = 0.0728 - 8.314 * 298.15 * kSurfactant;
    EXPECT_NEAR(burstRimSpeed(p, glm::vec4(0, 0, kThicknessNm, kSurfactant)), std::sqrt(2 * sigma / (1000 * 500e-9)), 1e-4);
}

// The front's arrival time against geodesic distance over the Taylor-Culick speed: the radius
// grows at that speed within 5%, and the front is round within two cells, from a poke at an
// extraordinary corner (the bubble's cube corners: valence 3) and one in a patch's middle.
void expectRoundHole(glm::dvec3 at) {
    Burst b(roundBubble(32), at);
    const Sphere sphere = fitSphere(b.scene->grid);
    ASSERT_LT(sphere.spread, 1e-5) << "the test bubble should be round";
    const double v = b.speed(), cell = b.cellSize();
    const double t = 0.5 * M_PI * sphere.radius / v; // the hole reaches the equator of the poke
    b.run(t);
    const auto record = b.engine->record();
    const glm::dvec3 origin(glm::vec3(b.poke.origin));
    double low = INFINITY, high = -INFINITY, sum_front = 0, sum_geodesic = 0;
    int reached = 0;
    forInterior(b.scene->grid, [&](uint32_t i) {
        const double d = geodesic(sphere, glm::dvec3(glm::vec3(b.scene->grid.cell_pos[i])), origin);
        const double front = record[i].x * v; // the hole's radius when it arrived here
        if (record[i].x > t) return;
        ++reached;
        if (d < 3 * cell) return;
        low = std::min(low, front - d), high = std::max(high, front - d);
        sum_front += front, sum_geodesic += d;
    });
    EXPECT_GT(reached, 1000);
    EXPECT_NEAR(sum_front / sum_geodesic, 1.0, 0.05) << "the hole grows at the Taylor-Culick speed";
    EXPECT_LT(high - low, 2 * cell) << "front radius spread " << (high - low) / cell << " cells";
    std::printf("front radius / geodesic distance %.4f, spread %.2f cells\n", sum_front / sum_geodesic, (high - low) / cell);
    // Nothing beyond the reach of the front at time t has gone, nothing well within it stays.
    int early = 0, late = 0;
    forInterior(b.scene->grid, [&](uint32_t i) {
        const double d = geodesic(sphere, glm::dvec3(glm::vec3(b.scene->grid.cell_pos[i])), origin);
        early += d > v * t + 2 * cell && record[i].x <= t;
        late += d < v * t - 2 * cell && record[i].x > t;
    });
    EXPECT_EQ(early, 0) << "cells gone before the front could reach them";
    EXPECT_EQ(late, 0) << "cells the front should have passed";
}

TEST(Burst, HoleIsRoundAndGrowsAtTheTaylorCulickSpeedFromAnExtraordinaryCorner) {
    expectRoundHole(glm::dvec3(1, 1, 1)); // a cube corner of the sphere's cage: valence 3
}

TEST(Burst, HoleIsRoundAndGrowsAtTheTaylorCulickSpeedFromAPatchInterior) {
    expectRoundHole(glm::dvec3(0.3, 0.2, 1.0));
}

TEST(Burst, FilmPlusRimVolumeIsConservedAndTheBubbleIsGoneAtThePredictedTime) {
    const glm::dvec3 at(0, 1, 0);
    Burst b(roundBubble(16), at);
    const Sphere sphere = fitSphere(b.scene->grid);
    const double v = b.speed();
    // The farthest film from the poke is its antipode.
    double farthest = 0;
    forInterior(b.scene->grid, [&](uint32_t i) {
        farthest = std::max(farthest, geodesic(sphere, glm::dvec3(glm::vec3(b.scene->grid.cell_pos[i])), glm::dvec3(glm::vec3(b.poke.origin))));
    });
    const double predicted = farthest / v;
    const BurstFigures start = burstFigures(b.scene->grid, b.fluid, *b.clock, b.engine->record(), b.film);
    const double total = start.film_volume_m3 + start.rim_volume_m3;
    EXPECT_EQ(start.rim_volume_m3, 0.0);
    for (int k = 1; k <= 19; ++k) {
        b.run(0.05 * predicted);
        const BurstFigures f = burstFigures(b.scene->grid, b.fluid, *b.clock, b.engine->record(), b.film);
        EXPECT_NEAR((f.film_volume_m3 + f.rim_volume_m3) / total, 1.0, 1e-5) << "at " << k * 5 << "% of the burst";
        if (k == 10) {
            EXPECT_GT(f.rim_volume_m3, 0.3 * total);
            EXPECT_GT(f.area_fraction, 0.4);
            EXPECT_LT(f.area_fraction, 0.6); // half the time: the hole reaches the equator
        }
        EXPECT_FALSE(f.gone_time_s) << "gone before the predicted time, at " << k * 5 << "%";
    }
    b.run(0.08 * predicted); // 103%
    const BurstFigures end = burstFigures(b.scene->grid, b.fluid, *b.clock, b.engine->record(), b.film);
    ASSERT_TRUE(end.gone_time_s) << end.area_fraction << " of the surface swept at 103% of " << predicted << " s";
    EXPECT_NEAR(*end.gone_time_s / predicted, 1.0, 0.03);
    EXPECT_NEAR(end.area_fraction, 1.0, 1e-6);
    EXPECT_NEAR(end.rim_volume_m3 / total, 1.0, 1e-5) << "the rim holds the film's liquid at the end";
}

// Two holes from opposite poles meet at the equator: the film is gone in half the time one
// hole takes, the liquid kept, the rims that meet left as droplets.
TEST(Burst, HolesMergeAndTheirRimsLeaveDroplets) {
    Burst b(roundBubble(16), glm::dvec3(0, 1, 0));
    const Sphere sphere = fitSphere(b.scene->grid);
    b.engine->seed(b.clock->pokePush(glm::dvec3(0, -1, 0)));
    const double half = 0.5 * M_PI * sphere.radius / b.speed();
    const double total = burstFigures(b.scene->grid, b.fluid, *b.clock, b.engine->record(), b.film).film_volume_m3;
    b.run(0.95 * half);
    EXPECT_FALSE(burstFigures(b.scene->grid, b.fluid, *b.clock, b.engine->record(), b.film).gone_time_s);
    b.run(0.1 * half);
    const auto record = b.engine->record();
    const BurstFigures f = burstFigures(b.scene->grid, b.fluid, *b.clock, record, b.film);
    ASSERT_TRUE(f.gone_time_s);
    EXPECT_NEAR(*f.gone_time_s / half, 1.0, 0.05);
    EXPECT_NEAR(f.rim_volume_m3 / total, 1.0, 1e-5);
    // The liquid ends as droplets near the equator, where the rims met.
    double near_equator = 0, droplets = 0;
    forInterior(b.scene->grid, [&](uint32_t i) {
        const double v = record[i].y * b.scene->grid.cell_pos[i].w;
        droplets += v;
        if (std::abs(b.scene->grid.cell_pos[i].y - sphere.centre.y) < 0.1 * sphere.radius) near_equator += v;
    });
    EXPECT_GT(near_equator / droplets, 0.5);
}

TEST(Burst, ThinFilmRupturesWhereItFallsBelowTheRuptureThickness) {
    auto scene = loadFluidScene("cube.gltf", 16);
    FluidParams fluid;
    std::vector<glm::vec4> film = uniformFilm(scene->grid);
    CpuBurstEngine engine(scene->grid, film);
    BurstClock clock(scene->grid, fluid, BurstParams{});
    ASSERT_TRUE(clock.rupturePush());
    EXPECT_EQ(engine.seed(*clock.rupturePush()), 0u) << "500 nm does not rupture at 10 nm";
    film[scene->grid.index(2, 5, 7)].z = 8.0f;
    film[scene->grid.index(4, 0, 0)].z = 3.0f;
    EXPECT_EQ(engine.seed(*clock.rupturePush()), 2u);
    fluid.rupture_nm = 0;
    EXPECT_FALSE(BurstClock(scene->grid, fluid, BurstParams{}).rupturePush()) << "0 turns rupture off";
}

TEST(Burst, AnOpenFilmBurstsToItsBoundary) {
    auto scene = loadFluidScene("ring_film.gltf", 16);
    FluidParams fluid;
    std::vector<glm::vec4> film = uniformFilm(scene->grid);
    CpuBurstEngine engine(scene->grid, film);
    BurstClock clock(scene->grid, fluid, BurstParams{});
    clock.start(film, 2.0);
    engine.seed(clock.pokePush(glm::vec3(scene->grid.cell_pos[scene->grid.index(0, 8, 8)])));
    double seconds = 0;
    while (engine.swept() < scene->grid.interiorCount() && seconds < 1.0) {
        for (const auto& p : clock.advance(1e-4)) engine.subStep(p);
        seconds += 1e-4;
    }
    const BurstFigures f = burstFigures(scene->grid, fluid, clock, engine.record(), film);
    ASSERT_TRUE(f.gone_time_s) << "an open film bursts to its rim";
    EXPECT_GT(*f.gone_time_s, 2.0);
    EXPECT_NEAR(f.rim_volume_m3 / (f.rim_volume_m3 + f.film_volume_m3), 1.0, 1e-6);
}

} // namespace
} // namespace bubble
