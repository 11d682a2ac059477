#pragma once
// The film lookup tables as sampled images (RGBA16F with their mip chains) for the render pass.
#include "film/film_lut.h"
#include "vk/image.h"

namespace bubble {

class FilmTextures {
public:
    FilmTextures(vk::Context& context, const FilmLuts& luts);

    const vk::Image& highlight() const { return highlight_; }
    const vk::Image& environment() const { return environment_; }
    // Linear filtering, linear between mip levels, clamped to the edges.
    VkSampler sampler() const { return sampler_; }
    // (W, H, max_thickness_nm, 0): what gpu::filmLutUv takes.
    gpu::vec4 info() const { return info_; }

private:
    vk::Image highlight_;
    vk::Image environment_;
    vk::Sampler sampler_;
    gpu::vec4 info_;
};

} // namespace bubble
