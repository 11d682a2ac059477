// The burst's GPU passes against the CPU reference, pass by pass, on a film of uneven
// thickness (so the rim's speed varies) with a rupture and a poke.
#include "support/fluid_scene.h"
#include "support/gpu_fixture.h"

#include "burst/burst_clock.h"
#include "burst/cpu_burst.h"
#include "burst/gpu_burst.h"
#include "fluid/fluid_state.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace bubble {
namespace {

using testing::GpuTest;

// Largest difference of the arrival times (relative to `time_scale`), rims (relative to the
// largest rim) and swept flags between two records, over every cell.
struct RecordDifference {
    double arrival = 0, rim = 0, share = 0;
    int flags = 0;
};
RecordDifference compare(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b, double time_scale) {
    RecordDifference d;
    double rim_max = 1e-30, share_max = 1e-30;
    for (size_t i = 0; i < a.size(); ++i) rim_max = std::max(rim_max, double(a[i].y)), share_max = std::max(share_max, double(a[i].z));
    for (size_t i = 0; i < a.size(); ++i) {
        const bool never_a = a[i].x >= 0.5f * gpu::kBurstNever, never_b = b[i].x >= 0.5f * gpu::kBurstNever;
        d.arrival = std::max(d.arrival, never_a != never_b ? INFINITY : never_a ? 0.0 : std::abs(a[i].x - b[i].x) / time_scale);
        d.rim = std::max(d.rim, std::abs(a[i].y - b[i].y) / rim_max);
        d.share = std::max(d.share, std::abs(a[i].z - b[i].z) / share_max);
        d.flags += a[i].w != b[i].w;
    }
    return d;
}

TEST_F(GpuTest, BurstPassesMatchCpu) {
    auto scene = testing::loadFluidScene("cube.gltf", 16);
    const FluidGrid& grid = scene->grid;
    FluidParams fluid;
    FluidState state = initialFluidState(grid, fluid); // 200-900 nm noise: the rim's speed varies
    std::vector<glm::vec4> film(state.cells.begin(), state.cells.begin() + long(grid.cellCount()));
    film[grid.index(1, 3, 4)].z = 5.0f; // ruptures
    const vk::Buffer film_buffer = vk::makeBuffer(context(), film, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

    CpuBurstEngine cpu(grid, film);
    GpuBurstEngine gpu(context(), grid);
    gpu.setFilm(film_buffer);
    BurstClock clock(grid, fluid, BurstParams{});
    clock.start(film, 0.0);
    const double scale = clock.subStep();

    ASSERT_EQ(cpu.seed(*clock.rupturePush()), 1u);
    ASSERT_EQ(gpu.seed(*clock.rupturePush()), 1u);
    auto d = compare(cpu.record(), gpu.record(), scale);
    EXPECT_EQ(d.arrival, 0.0) << "the rupture seed";
    for (int k = 0; k < 40; ++k) {
        if (k == 10) { // a poke on another face while the first hole opens
            const gpu::BurstPush poke = clock.pokePush(glm::dvec3(0.2, -0.3, 1.2));
            const uint32_t seeded = cpu.seed(poke);
            EXPECT_GT(seeded, 0u);
            EXPECT_EQ(gpu.seed(poke), seeded);
        }
        for (const gpu::BurstPush& p : clock.advance(scale)) {
            cpu.subStep(p);
            gpu.subStep(p);
        }
        d = compare(cpu.record(), gpu.record(), scale);
        ASSERT_LT(d.arrival, 1e-4) << "sub-step " << k;
        ASSERT_LT(d.rim, 1e-5) << "sub-step " << k;
        ASSERT_LT(d.share, 1e-5) << "sub-step " << k;
        ASSERT_EQ(d.flags, 0) << "sub-step " << k;
        ASSERT_EQ(gpu.swept(), cpu.swept()) << "sub-step " << k;
    }
    EXPECT_GT(cpu.swept(), 50u) << "the holes have opened";

    // The drawn state, ghosts included, and the droplets.
    const gpu::BurstPush at = clock.push(clock.clock());
    const vk::Buffer drawn(context(), GpuBurstEngine::drawBytes(grid), GpuBurstEngine::kDrawUsage, vk::MemoryUse::GpuOnly);
    context().submitOnce([&](VkCommandBuffer cmd) { gpu.recordDraw(cmd, at, drawn); });
    const auto gpu_drawn = vk::downloadVector<glm::vec4>(context(), drawn);
    const auto cpu_drawn = cpu.drawn(at);
    double worst = 0;
    int open = 0, gone = 0, droplets = 0;
    for (size_t i = 0; i < cpu_drawn.size(); ++i) {
        worst = std::max(worst, double(glm::length(cpu_drawn[i] - gpu_drawn[i]) / (1.0f + glm::length(cpu_drawn[i]))));
        if (i < grid.cellCount()) open += cpu_drawn[i].w > 0, gone += cpu_drawn[i].w < 0;
        else droplets += cpu_drawn[i].w > 0;
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(open, 0);
    EXPECT_GT(gone, 0);
    EXPECT_GT(droplets, 0) << "the rim sheds droplets";
}

// After the surface moved (rebuildFluidGeometry, then geometryChanged) the front runs on the
// new shape: as an engine made on that geometry runs it, to the bit, on the GPU and the CPU.
TEST_F(GpuTest, BurstFollowsItsGridsNewGeometry) {
    auto scene = testing::loadFluidScene("cube.gltf", 16);
    FluidGrid& grid = scene->grid;
    const FluidParams fluid;
    const FluidState state = initialFluidState(grid, fluid);
    const std::vector<glm::vec4> film(state.cells.begin(), state.cells.begin() + long(grid.cellCount()));
    const vk::Buffer film_buffer = vk::makeBuffer(context(), film, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    GpuBurstEngine moving(context(), grid);
    CpuBurstEngine moving_cpu(grid, film);
    std::vector<glm::dvec3> cage = scene->surface.limit.cagePositions();
    for (glm::dvec3& p : cage) p = glm::dvec3(1.6 * p.x, p.y, 0.8 * p.z + 0.1 * p.y);
    scene->surface.limit.setCagePositions(cage);
    rebuildFluidGeometry(grid, scene->surface);
    moving.geometryChanged();
    moving_cpu.geometryChanged();
    const FluidGrid fresh_grid = buildFluidGrid(scene->surface, 16);
    GpuBurstEngine fresh(context(), fresh_grid);
    CpuBurstEngine fresh_cpu(fresh_grid, film);
    for (GpuBurstEngine* e : {&moving, &fresh}) e->setFilm(film_buffer);
    BurstClock clock(grid, fluid, BurstParams{});
    clock.start(film, 0.0);
    const double scale = clock.subStep();
    const gpu::BurstPush poke = clock.pokePush(glm::dvec3(1.5, 0.2, 0.3));
    ASSERT_GT(moving.seed(poke), 0u);
    ASSERT_EQ(fresh.seed(poke), moving.seeded());
    moving_cpu.seed(poke);
    fresh_cpu.seed(poke);
    for (int k = 0; k < 20; ++k)
        for (const gpu::BurstPush& p : clock.advance(scale)) {
            moving.subStep(p), fresh.subStep(p);
            moving_cpu.subStep(p), fresh_cpu.subStep(p);
        }
    const auto a = moving.record(), b = fresh.record();
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)), 0);
    const auto c = moving_cpu.record(), d = fresh_cpu.record();
    EXPECT_EQ(std::memcmp(c.data(), d.data(), c.size() * sizeof(glm::vec4)), 0);
    EXPECT_GT(moving.swept(), 10u) << "the hole has opened";
}

} // namespace
} // namespace bubble
