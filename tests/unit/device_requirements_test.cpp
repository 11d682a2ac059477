// What bubble needs of a device's descriptor limits and features, checked before any device is
// created (vk/context.h's descriptorShortfall).
#include "vk/context.h"

#include <gtest/gtest.h>

namespace bubble {
namespace {

// Vulkan's guaranteed minimums: 16 sampled images, 12 uniform and 4 storage buffers a stage,
// 128 resources; dual-source blending is optional.
VkPhysicalDeviceLimits guaranteedLimits() {
    VkPhysicalDeviceLimits limits{};
    limits.maxPerStageDescriptorSampledImages = 16;
    limits.maxPerStageDescriptorStorageBuffers = 4;
    limits.maxPerStageDescriptorUniformBuffers = 12;
    limits.maxPerStageResources = 128;
    limits.maxFragmentDualSrcAttachments = 1;
    return limits;
}

TEST(DeviceRequirements, NamesTheLimitThatFallsShort) {
    VkPhysicalDeviceFeatures features{};
    features.dualSrcBlend = VK_TRUE;
    VkPhysicalDeviceLimits limits = guaranteedLimits();
    // The flow binds 12 storage buffers, 17 uniform texel buffers and their arrays again as 17
    // read-only storage buffers (fluid.h) a stage.
    EXPECT_EQ(vk::descriptorShortfall(limits, features), "maxPerStageDescriptorStorageBuffers is 4 where the flow binds 29 storage buffers a stage");
    limits.maxPerStageDescriptorStorageBuffers = 29;
    EXPECT_EQ(vk::descriptorShortfall(limits, features),
              "maxPerStageDescriptorSampledImages is 16 where the flow binds 17 uniform texel buffers a stage");
    limits.maxPerStageDescriptorSampledImages = 17;
    EXPECT_EQ(vk::descriptorShortfall(limits, features), "");
    features.dualSrcBlend = VK_FALSE;
    EXPECT_NE(vk::descriptorShortfall(limits, features).find("no dualSrcBlend"), std::string::npos);
}

} // namespace
} // namespace bubble
