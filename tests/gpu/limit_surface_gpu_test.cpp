// The limit surface evaluated on the GPU (OpenSubdiv's patch-basis GLSL) against the CPU
// Far::PatchTable reference, on every scene, including after the cage moves.
#include "support/gpu_fixture.h"

#include "subdiv/limit_surface_gpu.h"
#include "subdiv/subdivision_surface.h"

#include <random>

namespace bubble {
namespace {

using testing::GpuTest;

struct Errors {
    double position = 0, derivative = 0;
};

Errors compare(vk::Context& context, const LimitSurface& surface, const std::vector<SurfaceSample>& samples) {
    GpuLimitEvaluator evaluator(context, surface);
    const LimitSampleSet set(context, surface, samples);
    const auto gpu = evaluator.evaluate(set);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& p : surface.cagePositions()) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = glm::length(hi - lo);
    Errors e;
    double derivative_scale = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
        const LimitPoint cpu = surface.evaluate(samples[i].patch, samples[i].u, samples[i].v);
        e.position = std::max(e.position, glm::length(gpu[i].position - cpu.position) / diagonal);
        e.derivative = std::max({e.derivative, glm::length(gpu[i].du - cpu.du), glm::length(gpu[i].dv - cpu.dv)});
        derivative_scale = std::max({derivative_scale, glm::length(cpu.du), glm::length(cpu.dv)});
    }
    e.derivative /= derivative_scale;
    return e;
}

std::vector<SurfaceSample> randomSamples(int patches, int per_patch, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> uv(0.0f, 1.0f);
    std::vector<SurfaceSample> out;
    for (int p = 0; p < patches; ++p) {
        for (float c : {0.0f, 1.0f}) // patch corners: extraordinary points and Gregory end caps
            for (float d : {0.0f, 1.0f}) out.push_back({p, c, d});
        for (int k = 0; k < per_patch; ++k) out.push_back({p, uv(rng), uv(rng)});
    }
    return out;
}

class LimitSurfaceGpu : public GpuTest, public ::testing::WithParamInterface<const char*> {};

TEST_P(LimitSurfaceGpu, MatchesCpuPatchTable) {
    const auto surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/" + GetParam());
    const auto samples = randomSamples(surface.limit.patchCount(), 40, 5);
    const Errors e = compare(context(), surface.limit, samples);
    std::printf("%s: %zu samples, max position error %.2g of the diagonal, derivatives %.2g\n", GetParam(),
                samples.size(), e.position, e.derivative);
    EXPECT_LT(e.position, 1e-5);
    EXPECT_LT(e.derivative, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Scenes, LimitSurfaceGpu,
                         ::testing::Values("cube.gltf", "bubble.gltf", "torus.gltf", "icosahedron.gltf", "ring_film.gltf"));

TEST_F(GpuTest, LimitSurfaceFollowsAMovingCage) {
    auto surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf");
    const auto samples = randomSamples(surface.limit.patchCount(), 20, 9);
    GpuLimitEvaluator evaluator(context(), surface.limit);
    const LimitSampleSet set(context(), surface.limit, samples);
    const auto before = evaluator.evaluate(set);
    // Stretch the cage along x: the surface must follow, on both sides.
    auto moved = surface.limit.cagePositions();
    for (auto& p : moved) p.x *= 2.0;
    surface.limit.setCagePositions(moved);
    evaluator.updatePoints(surface.limit);
    const auto after = evaluator.evaluate(set);
    for (size_t i = 0; i < samples.size(); ++i) {
        const LimitPoint cpu = surface.limit.evaluate(samples[i].patch, samples[i].u, samples[i].v);
        EXPECT_NEAR(after[i].position.x, 2.0 * before[i].position.x, 1e-5);
        EXPECT_NEAR(after[i].position.y, before[i].position.y, 1e-5);
        EXPECT_LT(glm::length(after[i].position - cpu.position), 1e-5);
    }
}

// The patch points made on the GPU from a moved cage (stencils, no host refinement) give the
// CPU reference's surface over that cage, on every scene: regular patches, Gregory end caps,
// uniformly refined cages and open boundaries.
TEST_P(LimitSurfaceGpu, PatchPointsFromAMovedCageOnTheGpu) {
    auto surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/" + GetParam());
    const auto samples = randomSamples(surface.limit.patchCount(), 20, 11);
    GpuLimitEvaluator evaluator(context(), surface.limit);
    const LimitSampleSet set(context(), surface.limit, samples);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> wobble(-0.05, 0.05);
    auto moved = surface.limit.cagePositions();
    for (auto& p : moved) p = glm::dvec3(1.5 * p.x, p.y, 0.8 * p.z) + glm::dvec3(wobble(rng), wobble(rng), wobble(rng));
    evaluator.moveCage(moved);
    const auto gpu = evaluator.evaluate(set);
    surface.limit.setCagePositions(moved);
    double worst = 0, worst_du = 0, scale = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
        const LimitPoint cpu = surface.limit.evaluate(samples[i].patch, samples[i].u, samples[i].v);
        worst = std::max(worst, glm::length(gpu[i].position - cpu.position));
        worst_du = std::max({worst_du, glm::length(gpu[i].du - cpu.du), glm::length(gpu[i].dv - cpu.dv)});
        scale = std::max({scale, glm::length(cpu.position), glm::length(cpu.du)});
    }
    std::printf("%s: moved cage, max position error %.2g, derivatives %.2g (scale %.3g)\n", GetParam(), worst, worst_du, scale);
    EXPECT_LT(worst, 1e-5 * scale);
    EXPECT_LT(worst_du, 1e-4 * scale);
}

} // namespace
} // namespace bubble
