#include "render/test_card.h"

#include "vk/context.h"
#include "vk/pipeline.h"

#include "common/foundation.h"

namespace bubble {

TestCard::TestCard(vk::Context& context, VkFormat color_format, VkFormat depth_format) {
    const VkShaderStageFlags stages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    layout_ = vk::makePipelineLayout(context, {}, sizeof(gpu::TestCardPush), stages);
    const auto vert = vk::loadShader(context.device(), "render/test_card.vert");
    const auto frag = vk::loadShader(context.device(), "render/test_card.frag");
    vk::GraphicsPipelineDesc desc;
    desc.layout = layout_;
    desc.vertex = vert;
    desc.fragment = frag;
    desc.color_format = color_format;
    desc.depth_format = depth_format;
    desc.depth_test = depth_format != VK_FORMAT_UNDEFINED;
    desc.depth_write = desc.depth_test;
    pipeline_ = vk::makeGraphicsPipeline(context.device(), desc);
}

void TestCard::draw(VkCommandBuffer cmd, float angle_radians, float aspect) const {
    gpu::TestCardPush push{};
    push.sky_top = {0.20f, 0.35f, 0.70f, 1.0f};
    push.sky_bottom = {0.85f, 0.80f, 0.70f, 1.0f};
    push.angle = angle_radians;
    push.aspect = aspect;
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                       sizeof(push), &push);
    vkCmdDraw(cmd, 6, 1, 0, 0);
}

} // namespace bubble
