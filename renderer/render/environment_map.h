#pragma once
// An environment from an equirectangular HDR image (.hdr, .exr, anything OpenImageIO reads),
// turned into a mip-mapped cube map for the background and the film's reflections.
#include "vk/image.h"

#include <glm/glm.hpp>

#include <optional>
#include <string>

namespace bubble {

class EnvironmentMap {
public:
    // Throws InputError naming the file when it cannot be read, is not 2:1, or its decoded
    // pixels would take more than `max_memory_bytes`.
    EnvironmentMap(vk::Context& context, const std::string& path, double max_memory_bytes, uint32_t face_size = 0);
    // A 1x1 black placeholder: the procedural sky is used instead.
    explicit EnvironmentMap(vk::Context& context);

    const vk::Image& cube() const { return cube_; }
    VkSampler sampler() const { return sampler_; }
    bool loaded() const { return loaded_; }
    // The image's brightest region (the mean over a 1/64 x 1/32 block of it, the brightest
    // block): its direction in the map's frame and its colour, luminance 1 (a black image: none).
    struct Sun {
        glm::vec3 direction, colour;
    };
    const std::optional<Sun>& brightest() const { return brightest_; }

private:
    void upload(vk::Context& context, const std::vector<std::vector<float>>& faces, uint32_t size);
    vk::Image cube_;
    vk::Sampler sampler_;
    bool loaded_ = false;
    std::optional<Sun> brightest_;
};

// The direction through texel (x, y) of cube face `face` (Vulkan's +X, -X, +Y, -Y, +Z, -Z order).
glm::vec3 cubeFaceDirection(int face, float x, float y, uint32_t size);

} // namespace bubble
