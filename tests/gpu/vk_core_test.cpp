// The Vulkan core on the real device (lavapipe here): compute against the CPU, an offscreen
// draw of known geometry, the validation messenger, per-frame retirement and timestamps.
#include "support/gpu_fixture.h"

#include "common/foundation.h"
#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/frames.h"
#include "vk/image.h"
#include "vk/pipeline.h"

#include <cmath>
#include <cstring>
#include <random>

namespace bubble {
namespace {

using testing::GpuTest;

TEST_F(GpuTest, SaxpyKernelMatchesCpu) {
    const uint32_t n = 10007; // not a multiple of the workgroup: the bounds check matters
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> dist(-100.0f, 100.0f);
    std::vector<float> x(n), y(n);
    for (uint32_t i = 0; i < n; ++i) {
        x[i] = dist(rng);
        y[i] = dist(rng);
    }
    const float a = 1.75f;
    const VkDevice device = context().device();
    auto bx = vk::makeBuffer(context(), x, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    auto by = vk::makeBuffer(context(), y, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    // One float past the end stays untouched: the kernel writes exactly n values.
    std::vector<float> sentinel(n + 1, -12345.0f);
    auto bout = vk::makeBuffer(context(), sentinel, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);

    const auto set_layout = vk::makeDescriptorSetLayout(
        device, {vk::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT),
                 vk::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT),
                 vk::binding(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT)});
    const auto layout = vk::makePipelineLayout(context(), {set_layout}, sizeof(gpu::SaxpyPush),
                                               VK_SHADER_STAGE_COMPUTE_BIT);
    const auto shader = vk::loadShader(device, "test/saxpy.comp");
    const auto pipeline = vk::makeComputePipeline(context(), layout, shader);
    vk::DescriptorAllocator descriptors(device, 1, {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 3}});
    VkDescriptorSet set = descriptors.allocate(set_layout);
    vk::writeBufferDescriptor(device, set, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, bx.descriptor());
    vk::writeBufferDescriptor(device, set, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, by.descriptor());
    vk::writeBufferDescriptor(device, set, 2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, bout.descriptor());

    gpu::SaxpyPush push{a, n};
    context().submitOnce([&](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (n + BUBBLE_SAXPY_WORKGROUP - 1) / BUBBLE_SAXPY_WORKGROUP, 1, 1);
    });
    const auto out = vk::downloadVector<float>(context(), bout);
    double max_err = 0;
    size_t worst = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const double expected = double(a) * x[i] + y[i];
        // Float rounding of a*x and of the sum: error relative to the operands' size.
        const double scale = std::abs(double(a) * x[i]) + std::abs(y[i]);
        const double err = std::abs(out[i] - expected) / scale;
        if (err > max_err) max_err = err, worst = i;
    }
    EXPECT_LT(max_err, 1e-6) << "worst element " << worst;
    EXPECT_EQ(out[n], -12345.0f);
}

TEST_F(GpuTest, OffscreenDrawPutsKnownPixelsInKnownPlaces) {
    const uint32_t w = 64, h = 48;
    vk::OffscreenTarget target(context(), w, h);
    const VkDevice device = context().device();
    // A rectangle covering NDC x in [-0.5, 0.5], y in [0, 1]: the lower half of the middle
    // columns (Vulkan's y points down).
    const std::vector<float> vertices = {-0.5f, 0.0f, 0.5f, 0.0f, 0.5f, 1.0f,
                                         -0.5f, 0.0f, 0.5f, 1.0f, -0.5f, 1.0f};
    auto vbuf = vk::makeBuffer(context(), vertices, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    const auto layout = vk::makePipelineLayout(context(), {}, sizeof(gpu::SolidPush), VK_SHADER_STAGE_FRAGMENT_BIT);
    const auto vert = vk::loadShader(device, "test/solid.vert");
    const auto frag = vk::loadShader(device, "test/solid.frag");
    vk::GraphicsPipelineDesc desc;
    desc.layout = layout;
    desc.vertex = vert;
    desc.fragment = frag;
    desc.vertex_bindings = {{0, 2 * sizeof(float), VK_VERTEX_INPUT_RATE_VERTEX}};
    desc.vertex_attributes = {{0, 0, VK_FORMAT_R32G32_SFLOAT, 0}};
    desc.color_format = target.color().desc().format;
    desc.depth_format = target.depth().desc().format;
    desc.depth_test = true;
    const auto pipeline = vk::makeGraphicsPipeline(context(), desc);

    gpu::SolidPush push{{0.25f, 0.5f, 1.0f, 1.0f}};
    context().submitOnce([&](VkCommandBuffer cmd) {
        const float clear[4] = {0.0f, 0.0f, 0.0f, 1.0f};
        target.beginRendering(cmd, clear);
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        VkDeviceSize offset = 0;
        VkBuffer vb = vbuf;
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &offset);
        vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push), &push);
        vkCmdDraw(cmd, 6, 1, 0, 0);
        target.endRendering(cmd);
    });
    const auto rgba = target.readbackRgba(context());
    auto pixel = [&](uint32_t x, uint32_t y, int c) { return rgba[(size_t(y) * w + x) * 4 + c]; };
    // Inside: columns 16..47, rows 24..47.
    for (auto [x, y] : {std::pair{16u, 24u}, {47u, 47u}, {32u, 36u}}) {
        EXPECT_NEAR(pixel(x, y, 0), 0.25f, 1e-3) << x << "," << y;
        EXPECT_NEAR(pixel(x, y, 1), 0.5f, 1e-3) << x << "," << y;
        EXPECT_NEAR(pixel(x, y, 2), 1.0f, 1e-3) << x << "," << y;
    }
    // Outside: the clear colour.
    for (auto [x, y] : {std::pair{15u, 30u}, {48u, 30u}, {32u, 23u}, {0u, 0u}}) {
        EXPECT_EQ(pixel(x, y, 0), 0.0f) << x << "," << y;
        EXPECT_EQ(pixel(x, y, 2), 0.0f) << x << "," << y;
    }
    size_t covered = 0;
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) covered += pixel(x, y, 2) > 0.5f;
    EXPECT_EQ(covered, size_t(32 * 24));
}

TEST(ValidationMessenger, CountsAProvokedError) {
    vk::ContextOptions options;
    options.validate = true;
    options.quiet_validation = true;
    vk::Context context(options);
    ASSERT_EQ(context.validationErrorCount(), 0u);
    // usage = 0 breaks VUID-VkBufferCreateInfo-usage-requiredbitmask.
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 256;
    info.usage = 0;
    VkBuffer buffer = VK_NULL_HANDLE;
    if (vkCreateBuffer(context.device(), &info, nullptr, &buffer) == VK_SUCCESS)
        vkDestroyBuffer(context.device(), buffer, nullptr);
    EXPECT_GE(context.validationErrorCount(), 1u);
    EXPECT_NE(context.lastValidationMessage().find("usage"), std::string::npos)
        << context.lastValidationMessage();
}

// Synchronization validation is on with the layer: two writes to one buffer with no barrier
// between them are a hazard, and count as a validation error.
TEST(ValidationMessenger, CountsAMissingBarrier) {
    vk::ContextOptions options;
    options.validate = true;
    options.quiet_validation = true;
    options.device = "llvmpipe";
    vk::Context context(options);
    vk::Buffer buffer(context, 256, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::GpuOnly);
    context.submitOnce([&](VkCommandBuffer cmd) {
        vkCmdFillBuffer(cmd, buffer, 0, 256, 1);
        vkCmdFillBuffer(cmd, buffer, 0, 256, 2); // write after write, unordered
    });
    context.waitIdle();
    EXPECT_GE(context.validationErrorCount(), 1u);
    EXPECT_NE(context.lastValidationMessage().find("SYNC-HAZARD-WRITE-AFTER-WRITE"), std::string::npos)
        << context.lastValidationMessage();
}

TEST_F(GpuTest, FrameRingRetiresOnlyAfterTheFrameFence) {
    vk::FrameRing ring(context(), 2);
    int destroyed = 0;
    ring.begin();
    ring.retire([&] { ++destroyed; });
    ring.submit();
    EXPECT_EQ(destroyed, 0); // frame 0 may still be running
    ring.begin();            // slot 1: does not touch slot 0's retire list
    ring.submit();
    EXPECT_EQ(destroyed, 0);
    ring.begin(); // slot 0 again: its fence is waited for, then its objects go
    EXPECT_EQ(destroyed, 1);
    ring.submit();
    ring.waitAll();
    EXPECT_EQ(destroyed, 1);
}

TEST_F(GpuTest, TimestampsAdvanceAcrossWork) {
    vk::GpuTimer timer(context(), 2);
    vk::OffscreenTarget target(context(), 256, 256);
    context().submitOnce([&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        timer.write(cmd, 0);
        const float clear[4] = {1, 1, 1, 1};
        target.beginRendering(cmd, clear);
        target.endRendering(cmd);
        timer.write(cmd, 1);
    });
    const auto t = timer.read(2);
    EXPECT_GT(t[1], t[0]);
    EXPECT_LT(timer.milliseconds(t[0], t[1]), 1000.0);
}

TEST_F(GpuTest, PushConstantsOverTheLimitAreRefused) {
    const uint32_t limit = context().properties().limits.maxPushConstantsSize;
    EXPECT_THROW(vk::makePipelineLayout(context(), {}, limit + 4, VK_SHADER_STAGE_COMPUTE_BIT),
                 std::runtime_error);
}

TEST_F(GpuTest, ImageUploadRoundTrips) {
    vk::ImageDesc desc{5, 3};
    desc.format = VK_FORMAT_R32_SFLOAT;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    vk::Image image(context(), desc);
    std::vector<float> data(15);
    for (int i = 0; i < 15; ++i) data[i] = float(i) * 0.5f - 3.0f;
    vk::uploadImage(context(), image, data.data(), data.size() * sizeof(float));
    const auto bytes = vk::readbackImage(context(), image, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    ASSERT_EQ(bytes.size(), data.size() * sizeof(float));
    EXPECT_EQ(std::memcmp(bytes.data(), data.data(), bytes.size()), 0);
}

} // namespace
} // namespace bubble
