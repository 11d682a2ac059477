// The library's Simulation on lavapipe, driven as the viewer drives it: steps recorded into a
// caller's command buffers give the film the simulation's own steps give, the film recorded for
// drawing draws the picture render() makes, a ray finds the film, and a burst asked for there
// runs in recorded passes.
#include "simulation/simulation.h"

#include "fluid/gpu_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace bubble {
namespace {

SimulationSettings cubeOnTheGpu() {
    SimulationSettings s;
    s.scene = std::string(BUBBLE_SCENES_DIR) + "/cube.gltf";
    s.set("resolution", 16);
    s.warn = [](const std::string& text) { ADD_FAILURE() << "unexpected warning: " << text; };
    return s;
}

std::shared_ptr<vk::Context> testContext() {
    vk::ContextOptions options;
    options.validate = true;
    const char* device = std::getenv("BUBBLE_TEST_DEVICE");
    options.device = device && *device ? device : "llvmpipe";
    options.device_source = "BUBBLE_TEST_DEVICE";
    return std::make_shared<vk::Context>(options);
}

TEST(SimulationGpu, RecordedFramesStepDrawPickAndBurstAsTheSimulationDoes) {
    const auto context = testContext();
    Simulation direct(cubeOnTheGpu(), context);
    Simulation recorded(cubeOnTheGpu(), context);
    for (int s = 0; s < 3; ++s) {
        direct.flowStep();
        context->submitOnce([&](VkCommandBuffer cmd) { recorded.recordStep(cmd); });
    }
    EXPECT_EQ(recorded.totalSteps(), 3u);
    EXPECT_DOUBLE_EQ(recorded.time(), direct.time());
    const std::vector<float> a = direct.thicknessNm(), b = recorded.thicknessNm();
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-3f * a[i]) << "cell " << i;
    EXPECT_FALSE(recorded.ruptureFound()); // a fresh film has not thinned through

    // The film copied for drawing, drawn with the scene's camera, is render()'s picture.
    const int width = 48, height = 32;
    const std::vector<float> rendered = direct.render(width, height);
    RenderSettings lighting;
    applySceneLighting(recorded.scene(), lighting);
    recorded.renderer(lighting);
    const vk::OffscreenTarget target(*context, width, height, Simulation::kDisplayFormat);
    const vk::Buffer drawn(*context, recorded.drawnBytes(), Simulation::kDrawnUsage, vk::MemoryUse::GpuOnly);
    const OrbitCamera camera = recorded.camera(float(width) / float(height));
    context->submitOnce([&](VkCommandBuffer cmd) {
        recorded.recordDrawn(cmd, drawn);
        recorded.recordDraw(cmd, drawn, camera, target.color().get(), target.color().view(), {uint32_t(width), uint32_t(height)});
        vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    });
    const std::vector<float> pixels = target.readbackRgba(*context);
    ASSERT_EQ(pixels.size(), rendered.size());
    double worst = 0;
    for (size_t i = 0; i < pixels.size(); ++i) worst = std::max(worst, double(std::abs(pixels[i] - rendered[i])));
    EXPECT_LT(worst, 0.02);

    // The ray through the picture's centre meets the film; one turned away misses it.
    glm::vec3 origin, direction;
    camera.ray(0.5f, 0.5f, float(width) / float(height), origin, direction);
    const std::optional<Simulation::FilmHit> hit = recorded.filmAt(origin, direction);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->film, 0);
    EXPECT_GT(glm::dot(hit->point - origin, direction), 0.0f);
    EXPECT_FALSE(recorded.filmAt(origin, -direction));

    // Burst there: the recorded passes move its clock and sweep the film.
    recorded.burstAt(glm::dvec3(hit->point));
    EXPECT_TRUE(recorded.bursting());
    const double frame_s = recorded.params().dt / recorded.burstParams().slowdown;
    for (int f = 0; f < 5; ++f)
        context->submitOnce([&](VkCommandBuffer cmd) {
            recorded.recordBurst(cmd, frame_s);
            recorded.recordDrawn(cmd, drawn);
        });
    EXPECT_GT(recorded.burstClock(), 0.0);
    EXPECT_LE(recorded.burstClock(), 5 * frame_s * (1 + 1e-9));
    EXPECT_GT(recorded.figures().burst.area_fraction, 0.0);
    context->waitIdle();
    EXPECT_EQ(context->validationErrorCount(), 0u) << context->lastValidationMessage();
}

} // namespace
} // namespace bubble
