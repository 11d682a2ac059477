#include "vk/image.h"

#include "vk/buffer.h"
#include "vk/check.h"
#include "vk/context.h"

#include <Imath/half.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace bubble::vk {

bool isDepthFormat(VkFormat format) {
    return format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM ||
           format == VK_FORMAT_D24_UNORM_S8_UINT || format == VK_FORMAT_D32_SFLOAT_S8_UINT;
}

uint32_t bytesPerPixel(VkFormat format) {
    switch (format) {
    case VK_FORMAT_R8_UNORM:
        return 1;
    case VK_FORMAT_R16_SFLOAT:
        return 2;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_D32_SFLOAT:
    case VK_FORMAT_R16G16_SFLOAT:
        return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
        return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
        return 16;
    default:
        throw std::runtime_error("bytesPerPixel: unsupported format " + std::to_string(format));
    }
}

VkImageAspectFlags Image::aspect() const {
    return isDepthFormat(desc_.format) ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
}

Image::Image(Context& context, const ImageDesc& desc) : desc_(desc) {
    const VkDevice device = context.device();
    VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
    info.flags = desc.flags;
    info.imageType = VK_IMAGE_TYPE_2D;
    info.format = desc.format;
    info.extent = {desc.width, desc.height, 1};
    info.mipLevels = desc.mip_levels;
    info.arrayLayers = desc.layers;
    info.samples = desc.samples;
    info.tiling = VK_IMAGE_TILING_OPTIMAL;
    info.usage = desc.usage;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    VkImage raw;
    VK_CHECK(vkCreateImage(device, &info, nullptr, &raw));
    image_ = RawImage(device, raw);

    VkMemoryRequirements requirements;
    vkGetImageMemoryRequirements(device, raw, &requirements);
    memory_ = allocateMemory(context, requirements, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    VK_CHECK(vkBindImageMemory(device, raw, memory_, 0));

    VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    view_info.image = raw;
    view_info.viewType = desc.view_type;
    view_info.format = desc.format;
    view_info.subresourceRange = {aspect(), 0, desc.mip_levels, 0, desc.layers};
    VkImageView view;
    VK_CHECK(vkCreateImageView(device, &view_info, nullptr, &view));
    view_ = ImageView(device, view);
}

void transition(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                VkImageLayout to, uint32_t mip_levels, uint32_t layers) {
    VkImageMemoryBarrier2 barrier{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
    barrier.srcStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    barrier.srcAccessMask = VK_ACCESS_2_MEMORY_WRITE_BIT;
    barrier.dstStageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    barrier.dstAccessMask = VK_ACCESS_2_MEMORY_READ_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT;
    barrier.oldLayout = from;
    barrier.newLayout = to;
    barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    barrier.image = image;
    barrier.subresourceRange = {aspect, 0, mip_levels, 0, layers};
    VkDependencyInfo dep{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dep.imageMemoryBarrierCount = 1;
    dep.pImageMemoryBarriers = &barrier;
    vkCmdPipelineBarrier2(cmd, &dep);
}

void transition(VkCommandBuffer cmd, const Image& image, VkImageLayout from, VkImageLayout to) {
    transition(cmd, image.get(), image.aspect(), from, to, image.desc().mip_levels,
               image.desc().layers);
}

void uploadImageLevels(Context& context, const Image& image, const std::vector<std::vector<unsigned char>>& levels) {
    const auto& d = image.desc();
    if (levels.size() != d.mip_levels) throw std::runtime_error("uploadImageLevels: wrong number of mip levels");
    VkDeviceSize total = 0;
    std::vector<VkBufferImageCopy> regions;
    for (uint32_t level = 0; level < d.mip_levels; ++level) {
        const uint32_t w = std::max(1u, d.width >> level), h = std::max(1u, d.height >> level);
        const VkDeviceSize bytes = VkDeviceSize(w) * h * d.layers * bytesPerPixel(d.format);
        if (levels[level].size() != bytes)
            throw std::runtime_error("uploadImageLevels: level " + std::to_string(level) + " has the wrong size");
        VkBufferImageCopy region{};
        region.bufferOffset = total;
        region.imageSubresource = {image.aspect(), level, 0, d.layers};
        region.imageExtent = {w, h, 1};
        regions.push_back(region);
        total += (bytes + 15) & ~VkDeviceSize(15); // keep every level's offset aligned
    }
    Buffer staging(context, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUse::Upload);
    for (uint32_t level = 0; level < d.mip_levels; ++level)
        std::memcpy(static_cast<char*>(staging.mapped()) + regions[level].bufferOffset, levels[level].data(),
                    levels[level].size());
    context.submitOnce([&](VkCommandBuffer cmd) {
        transition(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        vkCmdCopyBufferToImage(cmd, staging, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(regions.size()),
                               regions.data());
        transition(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    });
}

void uploadImage(Context& context, const Image& image, const void* pixels, VkDeviceSize bytes) {
    if (image.desc().mip_levels != 1) throw std::runtime_error("uploadImage: use uploadImageLevels for mipmapped images");
    const auto* p = static_cast<const unsigned char*>(pixels);
    uploadImageLevels(context, image, {std::vector<unsigned char>(p, p + bytes)});
}

std::vector<unsigned char> readbackImage(Context& context, const Image& image, VkImageLayout layout) {
    const auto& d = image.desc();
    const VkDeviceSize bytes = VkDeviceSize(d.width) * d.height * bytesPerPixel(d.format);
    Buffer staging(context, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback);
    context.submitOnce([&](VkCommandBuffer cmd) {
        if (layout != VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL)
            transition(cmd, image, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        VkBufferImageCopy region{};
        region.imageSubresource = {image.aspect(), 0, 0, 1};
        region.imageExtent = {d.width, d.height, 1};
        vkCmdCopyImageToBuffer(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging, 1, &region);
        if (layout != VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL)
            transition(cmd, image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, layout);
    });
    std::vector<unsigned char> out(bytes);
    std::memcpy(out.data(), staging.mapped(), bytes);
    return out;
}

OffscreenTarget::OffscreenTarget(Context& context, uint32_t width, uint32_t height,
                                 VkFormat color_format, VkFormat depth_format) {
    ImageDesc color{width, height};
    color.format = color_format;
    color.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                  VK_IMAGE_USAGE_SAMPLED_BIT;
    color_ = Image(context, color);
    ImageDesc depth{width, height};
    depth.format = depth_format;
    depth.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    depth_ = Image(context, depth);
}

void OffscreenTarget::beginRendering(VkCommandBuffer cmd, const float clear_color[4]) {
    transition(cmd, color_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    transition(cmd, depth_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
    VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    color.imageView = color_.view();
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    std::memcpy(color.clearValue.color.float32, clear_color, 4 * sizeof(float));
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = depth_.view();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = {{0, 0}, {width(), height()}};
    info.layerCount = 1;
    info.colorAttachmentCount = 1;
    info.pColorAttachments = &color;
    info.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &info);
    VkViewport viewport{0, 0, float(width()), float(height()), 0, 1};
    VkRect2D scissor{{0, 0}, {width(), height()}};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
}

void OffscreenTarget::endRendering(VkCommandBuffer cmd) {
    vkCmdEndRendering(cmd);
    transition(cmd, color_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
               VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
}

namespace {
float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
} // namespace

std::vector<float> linearRgba(const std::vector<unsigned char>& bytes, VkFormat format, size_t pixels) {
    std::vector<float> rgba(pixels * 4);
    switch (format) {
    case VK_FORMAT_R16G16B16A16_SFLOAT: {
        const auto* h = reinterpret_cast<const Imath::half*>(bytes.data());
        for (size_t i = 0; i < rgba.size(); ++i) rgba[i] = float(h[i]);
        break;
    }
    case VK_FORMAT_R32G32B32A32_SFLOAT:
        std::memcpy(rgba.data(), bytes.data(), rgba.size() * sizeof(float));
        break;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB: {
        const bool srgb = format == VK_FORMAT_R8G8B8A8_SRGB || format == VK_FORMAT_B8G8R8A8_SRGB;
        const bool bgra = format == VK_FORMAT_B8G8R8A8_UNORM || format == VK_FORMAT_B8G8R8A8_SRGB;
        // The curve once per code, not once per channel of every pixel.
        static const std::array<float, 256> decoded = [] {
            std::array<float, 256> table{};
            for (size_t v = 0; v < table.size(); ++v) table[v] = srgbToLinear(float(v) / 255.0f);
            return table;
        }();
        for (size_t i = 0; i < rgba.size(); ++i) {
            const size_t c = i % 4, source = bgra && c < 3 ? i - c + (2 - c) : i;
            const uint8_t v = bytes[source];
            rgba[i] = (srgb && c != 3) ? decoded[v] : float(v) / 255.0f;
        }
        break;
    }
    default:
        throw std::runtime_error("linearRgba: unsupported colour format");
    }
    return rgba;
}

std::vector<float> OffscreenTarget::readbackRgba(Context& context) const {
    return linearRgba(readbackImage(context, color_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL), color_.desc().format,
                      size_t(width()) * height());
}

} // namespace bubble::vk
