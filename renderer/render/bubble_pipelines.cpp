#include "render/bubble_pipelines.h"

#include "vk/context.h"

#include "common/render.h"

#include <algorithm>
#include <string>

namespace bubble {

namespace {

// The passes into the HDR target: its formats and samples.
vk::GraphicsPipelineDesc hdrPass(VkSampleCountFlagBits samples) {
    vk::GraphicsPipelineDesc pass;
    pass.color_format = kHdrFormat;
    pass.depth_format = kDepthFormat;
    pass.samples = samples;
    return pass;
}

} // namespace

VkSampleCountFlagBits supportedSamples(const vk::Context& context, uint32_t wanted) {
    const VkPhysicalDeviceLimits& limits = context.properties().limits;
    const VkSampleCountFlags both = limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts;
    uint32_t count = 1;
    for (uint32_t c = 2; c <= std::min(wanted, 64u); c *= 2)
        if (both & c) count = c;
    return VkSampleCountFlagBits(count);
}

BubblePipelines::BubblePipelines(vk::Context& context, VkSampleCountFlagBits samples, VkFormat output_format,
                                 bool environment_loaded)
    : context_(context), samples_(samples), environment_loaded_(environment_loaded) {
    const VkDevice device = context.device();
    const auto fs = VK_SHADER_STAGE_FRAGMENT_BIT, vs = VK_SHADER_STAGE_VERTEX_BIT;
    // What the film reads per vertex or pixel, it reads as texels: lavapipe fetches those for all
    // lanes at once, where it loads from a storage buffer lane by lane.
    bubble_set = vk::makeDescriptorSetLayout(
        device, {vk::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, fs | vs), // the droplets' state
                 vk::binding(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, fs),
                 vk::binding(2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, fs),
                 vk::binding(3, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, vs),
                 vk::binding(4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, fs),
                 vk::binding(5, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, fs),
                 vk::binding(6, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, vs),
                 vk::binding(7, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, fs)});
    tonemap_set = vk::makeDescriptorSetLayout(device, {vk::binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, fs)});
    film_layout = vk::makePipelineLayout(context, {bubble_set}, sizeof(gpu::BubblePush), vs | fs);
    sky_layout = vk::makePipelineLayout(context, {bubble_set}, sizeof(gpu::SkyPush), fs);
    droplet_layout = vk::makePipelineLayout(context, {bubble_set}, sizeof(gpu::DropletPush), vs | fs);
    tonemap_layout = vk::makePipelineLayout(context, {tonemap_set}, sizeof(gpu::TonemapPush), fs);

    const auto fullscreen = vk::loadShader(device, "render/fullscreen.vert");
    const auto sky_frag = vk::loadShader(device, "render/sky.frag");
    film_vertex_ = vk::loadShader(device, "render/bubble.vert");
    film_fragment_ = vk::loadShader(device, "render/bubble.frag");
    const auto tonemap_frag = vk::loadShader(device, "render/tonemap.frag");
    const auto tonemap_samples_frag = vk::loadShader(device, "render/tonemap_samples.frag");
    const auto droplet_vert = vk::loadShader(device, "render/droplet.vert");
    const auto droplet_frag = vk::loadShader(device, "render/droplet.frag");

    // The sky into the HDR pass, or into the kept background image (no depth).
    vk::SpecializationConstants environment_source;
    environment_source.add(0, uint32_t(environment_loaded)); // environment.h
    vk::GraphicsPipelineDesc sky_pass = hdrPass(samples);
    sky_pass.layout = sky_layout;
    sky_pass.vertex = fullscreen;
    sky_pass.fragment = sky_frag;
    sky_pass.fragment_spec = &environment_source;
    sky = vk::makeGraphicsPipeline(context, sky_pass);
    sky_pass.depth_format = VK_FORMAT_UNDEFINED;
    sky_kept = vk::makeGraphicsPipeline(context, sky_pass);
    sky_pass.samples = VK_SAMPLE_COUNT_1_BIT; // outside the film's bounds, multisampled
    if (samples != VK_SAMPLE_COUNT_1_BIT) sky_single = vk::makeGraphicsPipeline(context, sky_pass);

    // Droplets are opaque: drawn before the film, which blends over those behind it.
    vk::GraphicsPipelineDesc droplet_pass = hdrPass(samples);
    droplet_pass.layout = droplet_layout;
    droplet_pass.vertex = droplet_vert;
    droplet_pass.fragment = droplet_frag;
    droplet_pass.fragment_spec = &environment_source;
    droplet_pass.depth_test = true;
    droplet_pass.depth_write = true;
    droplets = vk::makeGraphicsPipeline(context, droplet_pass);

    vk::GraphicsPipelineDesc tonemap_pass;
    tonemap_pass.layout = tonemap_layout;
    tonemap_pass.vertex = fullscreen;
    tonemap_pass.fragment = tonemap_frag;
    tonemap_pass.color_format = output_format;
    tonemap = vk::makeGraphicsPipeline(context, tonemap_pass);
    if (samples != VK_SAMPLE_COUNT_1_BIT && (context.properties().limits.sampledImageColorSampleCounts & samples)) {
        vk::SpecializationConstants sample_count;
        sample_count.add(0, uint32_t(samples)); // tonemap_samples.frag's kSamples
        tonemap_pass.fragment = tonemap_samples_frag;
        tonemap_pass.fragment_spec = &sample_count;
        tonemap_samples = vk::makeGraphicsPipeline(context, tonemap_pass);
    }
}

const BubblePipelines::Film& BubblePipelines::film(uint32_t view) {
    if (auto it = films_.find(view); it != films_.end()) return it->second;
    vk::GraphicsPipelineDesc pass = hdrPass(samples_);
    pass.layout = film_layout;
    pass.vertex = film_vertex_;
    pass.fragment = film_fragment_;
    vk::SpecializationConstants constants;
    constants.add(0, uint32_t(environment_loaded_)).add(1, view); // environment.h, bubble.frag
    pass.fragment_spec = &constants;
    pass.depth_test = true;
    pass.dynamic_depth_test = true; // only droplets write depth: without them the test is skipped
    pass.depth_write = false; // a transparent film: each side blends over what is behind it
    pass.blend = {};
    pass.blend.blendEnable = VK_TRUE;
    pass.blend.srcColorBlendFactor = VK_BLEND_FACTOR_ONE;
    pass.blend.dstColorBlendFactor = VK_BLEND_FACTOR_SRC1_COLOR; // per-channel transmittance
    pass.blend.colorBlendOp = VK_BLEND_OP_ADD;
    pass.blend.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE; // alpha: coverage over what is behind
    pass.blend.dstAlphaBlendFactor = VK_BLEND_FACTOR_SRC1_ALPHA;
    pass.blend.alphaBlendOp = VK_BLEND_OP_ADD;
    pass.blend.colorWriteMask = 0xf;
    Film made;
    pass.cull = VK_CULL_MODE_FRONT_BIT; // far side first
    made.far_side = vk::makeGraphicsPipeline(context_, pass);
    pass.cull = VK_CULL_MODE_BACK_BIT;
    made.near_side = vk::makeGraphicsPipeline(context_, pass);
    return films_.emplace(view, std::move(made)).first->second;
}

std::vector<vk::NamedPipeline> BubblePipelines::named() const {
    std::vector<vk::NamedPipeline> named;
    const std::pair<const char*, const vk::Pipeline*> passes[] = {
        {"sky", &sky}, {"sky_kept", &sky_kept}, {"sky_single", &sky_single},
        {"droplets", &droplets}, {"tonemap", &tonemap}, {"tonemap_samples", &tonemap_samples}};
    for (const auto& [name, pipeline] : passes)
        if (*pipeline) named.push_back({std::string("render.") + name, *pipeline});
    for (const auto& [view, made] : films_) {
        const std::string name = "render.film" + std::to_string(view);
        named.push_back({name + ".far", made.far_side});
        named.push_back({name + ".near", made.near_side});
    }
    return named;
}

} // namespace bubble
