#pragma once
// The bubble pass's descriptor set layouts, pipeline layouts and graphics pipelines, apart from
// its images and buffers: the renderer holds one, and `bubble info --pipelines` builds one alone
// on a device that only compiles.
#include "vk/handle.h"
#include "vk/pipeline.h"

#include <map>
#include <vector>

namespace bubble {

namespace vk {
class Context;
}

constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// The most samples up to `wanted` that the device renders colour and depth with.
VkSampleCountFlagBits supportedSamples(const vk::Context& context, uint32_t wanted);

class BubblePipelines {
public:
    // `samples`: the HDR target's; `environment_loaded`: an environment image (environment.h's
    // constant), else the procedural sky.
    BubblePipelines(vk::Context& context, VkSampleCountFlagBits samples, VkFormat output_format, bool environment_loaded);

    struct Film {
        vk::Pipeline far_side, near_side;
    };
    // The film's pipelines for a view (render.h's kFilmView), made when it is first drawn: each
    // view's code compiled alone.
    const Film& film(uint32_t view);
    // Every pipeline made so far: "render.<pass>", the film's "render.film<view>.far|near".
    std::vector<vk::NamedPipeline> named() const;

    vk::DescriptorSetLayout bubble_set, tonemap_set;
    vk::PipelineLayout film_layout, sky_layout, droplet_layout, tonemap_layout;
    // tonemap_samples: the tone map from the multisampled target itself (tonemap_samples.frag),
    // where the output needs no resolved HDR image; null where the device cannot sample it.
    vk::Pipeline sky, sky_kept, sky_single, droplets, tonemap, tonemap_samples;

private:
    vk::Context& context_;
    VkSampleCountFlagBits samples_;
    bool environment_loaded_;
    vk::ShaderModule film_vertex_, film_fragment_;
    std::map<uint32_t, Film> films_; // by view
};

} // namespace bubble
