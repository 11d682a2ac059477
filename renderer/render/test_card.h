#pragma once
// The foundation's test card: a sky gradient and a turning RGB triangle. It is what the
// viewer and the headless path show until the bubble pass draws the film.
#include "vk/handle.h"

namespace bubble {
namespace vk {
class Context;
}

class TestCard {
public:
    TestCard(vk::Context& context, VkFormat color_format, VkFormat depth_format);
    // Records the draw inside an active rendering scope with viewport and scissor set.
    void draw(VkCommandBuffer cmd, float angle_radians, float aspect) const;

private:
    vk::PipelineLayout layout_;
    vk::Pipeline pipeline_;
};

} // namespace bubble
