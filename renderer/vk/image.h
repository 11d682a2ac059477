#pragma once
// Images with their own memory and a view, layout transitions, upload, and the offscreen
// colour + depth target that headless rendering reads back.
#include "vk/handle.h"

#include <vector>

namespace bubble::vk {

class Context;

struct ImageDesc {
    uint32_t width = 1;
    uint32_t height = 1;
    uint32_t layers = 1;
    uint32_t mip_levels = 1;
    VkFormat format = VK_FORMAT_R8G8B8A8_UNORM;
    VkImageUsageFlags usage = VK_IMAGE_USAGE_SAMPLED_BIT;
    VkImageViewType view_type = VK_IMAGE_VIEW_TYPE_2D;
    VkImageCreateFlags flags = 0; // e.g. VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
};

class Image {
public:
    Image() = default;
    Image(Context& context, const ImageDesc& desc);

    VkImage get() const { return image_; }
    operator VkImage() const { return image_; }
    VkImageView view() const { return view_; }
    const ImageDesc& desc() const { return desc_; }
    VkImageAspectFlags aspect() const;

private:
    ImageDesc desc_;
    RawImage image_;
    Memory memory_;
    ImageView view_;
};

bool isDepthFormat(VkFormat format);
uint32_t bytesPerPixel(VkFormat format);

// A full-image layout transition with broad stage masks: simple and correct; the passes that
// need finer barriers write their own.
void transition(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to);
void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                VkImageLayout to, uint32_t mip_levels = 1, uint32_t layers = 1);

// Uploads mip 0 of every layer (tightly packed, layer after layer) and leaves the image in
// SHADER_READ_ONLY_OPTIMAL. The image needs TRANSFER_DST usage.
void uploadImage(Context& context, const Image& image, const void* pixels, VkDeviceSize bytes);
// The same for every mip level: levels[k] holds level k (all layers, tightly packed).
void uploadImageLevels(Context& context, const Image& image, const std::vector<std::vector<unsigned char>>& levels);

// Reads mip 0, layer 0 back as tightly packed pixels; the image must be in `layout`
// and is left there. The image needs TRANSFER_SRC usage.
std::vector<unsigned char> readbackImage(Context& context, const Image& image, VkImageLayout layout);
// `pixels` texels of `format` as linear RGBA floats, row-major: half and 32-bit floats as they
// are, 8-bit sRGB formats decoded, 8-bit UNORM as stored, blue-first formats reordered.
std::vector<float> linearRgba(const std::vector<unsigned char>& bytes, VkFormat format, size_t pixels);

// Colour (HDR by default) + depth attachments for offscreen drawing with dynamic rendering.
class OffscreenTarget {
public:
    OffscreenTarget(Context& context, uint32_t width, uint32_t height,
                    VkFormat color_format = VK_FORMAT_R16G16B16A16_SFLOAT,
                    VkFormat depth_format = VK_FORMAT_D32_SFLOAT);

    uint32_t width() const { return color_.desc().width; }
    uint32_t height() const { return color_.desc().height; }
    const Image& color() const { return color_; }
    const Image& depth() const { return depth_; }

    // Transitions both attachments to attachment layouts and begins rendering with clears.
    void beginRendering(VkCommandBuffer cmd, const float clear_color[4]);
    // Ends rendering and moves colour to TRANSFER_SRC for readback.
    void endRendering(VkCommandBuffer cmd);
    // Linear RGBA floats, row-major from the top-left; colour must have been ended.
    std::vector<float> readbackRgba(Context& context) const;

private:
    Image color_;
    Image depth_;
};

} // namespace bubble::vk
