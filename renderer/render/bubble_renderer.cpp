#include "render/bubble_renderer.h"

#include "scene/input_error.h"
#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <array>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace bubble {

namespace {

VkRect2D wholeFrame(VkExtent2D extent) { return {{0, 0}, extent}; }

// `area`: the part of the frame of size `extent` drawn (and resolved); the viewport is the frame's.
// `resolve`: the single-sample image a multisampled `color` is averaged into at the end.
void beginRendering(VkCommandBuffer cmd, VkImageView color, VkImageView depth, VkExtent2D extent, VkRect2D area,
                    VkAttachmentLoadOp load, VkImageView resolve = VK_NULL_HANDLE, bool depth_tested = true) {
    VkRenderingAttachmentInfo c{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    c.imageView = color;
    c.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    c.loadOp = load;
    c.storeOp = resolve ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    if (resolve) {
        c.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
        c.resolveImageView = resolve;
        c.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    VkRenderingAttachmentInfo d{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    d.imageView = depth;
    d.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    d.loadOp = depth_tested ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    d.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    d.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
    info.renderArea = area;
    info.layerCount = 1;
    info.colorAttachmentCount = 1;
    info.pColorAttachments = &c;
    info.pDepthAttachment = depth ? &d : nullptr;
    vkCmdBeginRendering(cmd, &info);
    VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0, 1};
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &area);
}

// The pixels the film's tessellation can touch in a frame of size `extent`: its vertices'
// projections, grown by a pixel (the triangles between lie in their hull); the whole frame when
// one lies behind the eye. At least one pixel, so the area stays a valid render area.
VkRect2D screenBounds(const std::vector<glm::vec3>& vertices, const glm::mat4& view_proj, VkExtent2D extent) {
    glm::vec2 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
    for (const glm::vec3& v : vertices) {
        const glm::vec4 clip = view_proj * glm::vec4(v, 1.0f);
        if (clip.w < 1e-4f) return wholeFrame(extent);
        const glm::vec2 ndc = glm::vec2(clip) / clip.w;
        lo = glm::min(lo, ndc), hi = glm::max(hi, ndc);
    }
    const glm::vec2 size(extent.width, extent.height);
    const glm::ivec2 first = glm::clamp(glm::ivec2(glm::floor((0.5f * lo + 0.5f) * size)) - 1, glm::ivec2(0), glm::ivec2(size) - 1);
    const glm::ivec2 last = glm::clamp(glm::ivec2(glm::ceil((0.5f * hi + 0.5f) * size)) + 1, first + 1, glm::ivec2(size));
    return {{first.x, first.y}, {uint32_t(last.x - first.x), uint32_t(last.y - first.y)}};
}

// The parts of a frame of size `extent` outside `area`: the bands above and below it, and those
// to its left and right.
std::vector<VkRect2D> outside(VkRect2D area, VkExtent2D extent) {
    const int32_t top = area.offset.y, bottom = area.offset.y + int32_t(area.extent.height);
    const int32_t left = area.offset.x, right = area.offset.x + int32_t(area.extent.width);
    const int32_t w = int32_t(extent.width), h = int32_t(extent.height);
    std::vector<VkRect2D> parts;
    auto add = [&](int32_t x0, int32_t y0, int32_t x1, int32_t y1) {
        if (x1 > x0 && y1 > y0) parts.push_back({{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}});
    };
    add(0, 0, w, top);
    add(0, bottom, w, h);
    add(0, top, left, bottom);
    add(right, top, w, bottom);
    return parts;
}

} // namespace

BubbleRenderer::BubbleRenderer(vk::Context& context, const LimitSurface& surface, const FilmLuts& luts,
                               VkFormat output_format, const RenderSettings& settings, const std::string& environment)
    : context_(context), settings_(settings), film_(context, luts),
      environment_(environment.empty() ? std::make_unique<EnvironmentMap>(context)
                                       : std::make_unique<EnvironmentMap>(context, environment, settings.max_memory_bytes)),
      lut_texels_per_nm_(float((luts.params.thickness_samples - 1) / luts.params.max_thickness_nm)) {
    const VkDevice device = context.device();
    output_format_ = output_format;
    if (settings_.sun_from_environment) {
        const auto& sun = environment_->brightest();
        if (!sun) throw InputError("--sun-from-environment: " + environment + ": the environment image is black: it has no sun to take");
        // From the map's frame into the world's: the inverse of the environment's turn.
        const float c = std::cos(settings_.environment_rotation), s = std::sin(settings_.environment_rotation);
        const glm::vec3 d = sun->direction;
        settings_.sun_direction = glm::normalize(glm::vec3(c * d.x + s * d.z, d.y, -s * d.x + c * d.z));
        settings_.sun_colour = sun->colour;
    }
    msaa_samples_ = supportedSamples(context, std::max(settings.samples, 1u));
    if (msaa_samples_ != settings.samples)
        std::fprintf(stderr, "bubble: note: the device anti-aliases with %u samples, not %u\n", uint32_t(msaa_samples_), settings.samples);
    const uint32_t max_sets = 16;
    pool_ = vk::makeDescriptorPool(device, max_sets,
                                   {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, max_sets},
                                    {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 3 * max_sets},
                                    {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4 * max_sets},
                                    {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, max_sets}},
                                   VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT);
    evaluator_ = std::make_unique<GpuLimitEvaluator>(context, surface);
    tessellate(surface); // the levels of detail too: the index buffer holds them all
    index_buffer_ = vk::makeBuffer(context, detail_.indices, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    hdr_sampler_ = vk::makeSampler(device, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE, 0.0f);

    environment_uniform_ = vk::Buffer(context, sizeof(gpu::EnvironmentUniform),
                                      VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::GpuOnly);
    pipelines_ = std::make_unique<BubblePipelines>(context, msaa_samples_, output_format, environment_->loaded());
}

BubbleRenderer::~BubbleRenderer() = default;

void BubbleRenderer::tessellate(const LimitSurface& surface) {
    const uint32_t t = settings_.tessellation;
    requireTessellationLimits(context_, uint64_t(surface.patchCount()), t);
    std::vector<SurfaceSample> samples;
    for (int p = 0; p < surface.patchCount(); ++p)
        for (uint32_t j = 0; j <= t; ++j)
            for (uint32_t i = 0; i <= t; ++i) samples.push_back({p, float(i) / t, float(j) / t});
    samples_ = std::make_unique<LimitSampleSet>(context_, surface, samples);
    placeVertices(surface);
    // Room for every triangle of the finest level on both sides.
    lit_indices_ = vk::Buffer(context_, 2 * detail_.levels[0].index_count * sizeof(uint32_t),
                              VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::GpuOnly);
    indices_.assign(detail_.indices.begin(), detail_.indices.begin() + detail_.levels[0].index_count);
    // The patches view's colours: greedy over patches that share a point of the tessellation,
    // so neighbours (across an edge or a corner) never match while 8 colours suffice.
    const uint32_t side = t + 1, patches = uint32_t(surface.patchCount());
    std::map<std::tuple<long, long, long>, std::vector<uint32_t>> at_point;
    auto key = [](glm::vec3 v) { return std::make_tuple(std::lround(v.x * 1e4), std::lround(v.y * 1e4), std::lround(v.z * 1e4)); };
    for (uint32_t p = 0; p < patches; ++p)
        for (uint32_t k = 0; k < side * side; ++k)
            if (k / side == 0 || k / side == t || k % side == 0 || k % side == t) at_point[key(vertices_[p * side * side + k])].push_back(p);
    std::vector<std::vector<uint32_t>> neighbours(patches);
    for (const auto& [point, ps] : at_point)
        for (uint32_t a : ps)
            for (uint32_t b : ps)
                if (a != b) neighbours[a].push_back(b);
    std::vector<uint32_t> colours(patches, 0);
    for (uint32_t p = 0; p < patches; ++p) {
        uint32_t taken = 0;
        for (uint32_t q : neighbours[p])
            if (q < p) taken |= 1u << colours[q];
        uint32_t c = 0;
        while (c < 8 && (taken & (1u << c))) ++c;
        colours[p] = c % 8;
    }
    patch_colours_ = vk::makeBuffer(context_, colours, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT);
    patch_colour_view_ = vk::makeBufferView(context_.device(), patch_colours_, VK_FORMAT_R32_UINT);
    limit_view_ = vk::makeBufferView(context_.device(), samples_->results(), VK_FORMAT_R32G32B32A32_SFLOAT);
    patches_ = patches;
}

void BubbleRenderer::placeVertices(const LimitSurface& surface) {
    evaluator_->updatePoints(surface);
    const auto points = evaluator_->evaluate(*samples_); // into the samples' results, which the film's shaders read
    vertices_.clear();
    std::vector<glm::vec3> normals;
    for (const auto& p : points) {
        vertices_.push_back(glm::vec3(p.position));
        glm::dvec3 n(0.0);
        normals.push_back(p.tryNormal(n) ? glm::vec3(n) : glm::vec3(0.0f)); // none: reaches nothing on its own
    }
    detail_ = buildDetailLevels(vertices_, uint32_t(surface.patchCount()), settings_.tessellation); // indices by topology, errors by shape
    normals_ = std::move(normals);
    lit_key_.reset(); // the lit triangles are sorted again
}

void BubbleRenderer::updateSurface(const LimitSurface& surface) {
    if (uint32_t(surface.patchCount()) != patches_)
        throw std::invalid_argument("BubbleRenderer::updateSurface: the surface has another topology");
    placeVertices(surface);
}

VkDescriptorSet BubbleRenderer::bubbleSet(const vk::Buffer& fluid_state, uint32_t fluid_n) {
    if (auto it = bubble_sets_.find({fluid_state.get(), fluid_n}); it != bubble_sets_.end()) return it->second.set;
    const VkDevice device = context_.device();
    const VkDescriptorSet set = vk::allocateDescriptorSet(device, pool_, pipelines_->bubble_set);
    // The film reads the cells (the first plane) as texels.
    const VkDeviceSize cells = std::min<VkDeviceSize>(VkDeviceSize(patches_) * (fluid_n + 2) * (fluid_n + 2),
                                                      fluid_state.size() / sizeof(glm::vec4));
    vk::BufferView cell_view = vk::makeBufferView(device, fluid_state, VK_FORMAT_R32G32B32A32_SFLOAT, cells * sizeof(glm::vec4));
    const auto read_only = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    vk::writeBufferDescriptor(device, set, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, fluid_state.descriptor());
    vk::writeImageDescriptor(device, set, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, film_.highlight().view(),
                             film_.sampler(), read_only);
    vk::writeImageDescriptor(device, set, 2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, film_.environment().view(),
                             film_.sampler(), read_only);
    vk::writeTexelBufferDescriptor(device, set, 3, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, limit_view_);
    vk::writeImageDescriptor(device, set, 4, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, environment_->cube().view(),
                             environment_->sampler(), read_only);
    vk::writeBufferDescriptor(device, set, 5, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, environment_uniform_.descriptor());
    vk::writeTexelBufferDescriptor(device, set, 6, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, patch_colour_view_);
    vk::writeTexelBufferDescriptor(device, set, 7, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, cell_view);
    bubble_sets_[{fluid_state.get(), fluid_n}] = {set, std::move(cell_view)};
    return set;
}

void BubbleRenderer::ensureTarget(VkExtent2D extent) {
    if (target_ && target_->width() == extent.width && target_->height() == extent.height && tonemap_set_) return;
    // The old target and its tone-map set may still be in use by a frame in flight.
    if (retire_ && target_) {
        auto old = std::make_shared<std::unique_ptr<vk::OffscreenTarget>>(std::move(target_));
        auto old_images = std::make_shared<std::array<vk::Image, 5>>(
            std::array<vk::Image, 5>{std::move(msaa_color_), std::move(msaa_depth_), std::move(background_),
                                     std::move(single_background_), std::move(kept_display_)});
        const VkDevice device = context_.device();
        const VkDescriptorPool pool = pool_;
        const std::array<VkDescriptorSet, 3> sets{tonemap_set_, kept_display_set_, samples_set_};
        retire_([old, old_images, device, pool, sets]() mutable {
            for (VkDescriptorSet set : sets)
                if (set) vkFreeDescriptorSets(device, pool, 1, &set);
            old.reset();
            old_images.reset();
        });
        tonemap_set_ = kept_display_set_ = samples_set_ = VK_NULL_HANDLE;
    } else {
        context_.waitIdle();
    }
    target_ = std::make_unique<vk::OffscreenTarget>(context_, extent.width, extent.height, kHdrFormat, kDepthFormat);
    if (msaa_samples_ != VK_SAMPLE_COUNT_1_BIT) {
        vk::ImageDesc color{extent.width, extent.height};
        color.format = kHdrFormat;
        color.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT; // the kept background's copy
        if (pipelines_->tonemap_samples) color.usage |= VK_IMAGE_USAGE_SAMPLED_BIT;
        color.samples = msaa_samples_;
        msaa_color_ = vk::Image(context_, color);
        vk::ImageDesc depth = color;
        depth.format = kDepthFormat;
        depth.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT;
        msaa_depth_ = vk::Image(context_, depth);
    }
    vk::ImageDesc background{extent.width, extent.height};
    background.format = kHdrFormat;
    background.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    background.samples = msaa_samples_; // as the frame's: copied into it whole
    background_ = vk::Image(context_, background);
    // The tone map reads the HDR target, and the single-sample background for the kept display.
    auto toneMapSet = [&](VkDescriptorSet& set, const vk::Image& image) {
        if (set) vkFreeDescriptorSets(context_.device(), pool_, 1, &set);
        set = vk::allocateDescriptorSet(context_.device(), pool_, pipelines_->tonemap_set);
        vk::writeImageDescriptor(context_.device(), set, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, image.view(), hdr_sampler_,
                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    };
    if (msaa_samples_ != VK_SAMPLE_COUNT_1_BIT) {
        background.samples = VK_SAMPLE_COUNT_1_BIT;
        background.usage |= VK_IMAGE_USAGE_SAMPLED_BIT;
        single_background_ = vk::Image(context_, background);
        vk::ImageDesc display{extent.width, extent.height};
        display.format = output_format_;
        display.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        kept_display_ = vk::Image(context_, display);
        toneMapSet(kept_display_set_, single_background_);
        if (pipelines_->tonemap_samples) toneMapSet(samples_set_, msaa_color_);
    }
    kept_background_key_.clear(); // drawn before its first use
    kept_display_key_.clear();
    toneMapSet(tonemap_set_, target_->color());
}

void BubbleRenderer::record(VkCommandBuffer cmd, const vk::Buffer& fluid_state, uint32_t fluid_n,
                            const OrbitCamera& camera, VkImage output_image, VkImageView output_view, VkExtent2D extent) {
    ensureTarget(extent);
    const float aspect = float(extent.width) / float(extent.height);
    const glm::mat4 view_proj = camera.projection(aspect) * camera.view();
    const glm::vec3 eye = camera.position();
    const VkDescriptorSet set = bubbleSet(fluid_state, fluid_n);

    // The environment's controls, after the frames before have read them.
    gpu::EnvironmentUniform environment{};
    environment.turn = glm::vec4(std::cos(settings_.environment_rotation), std::sin(settings_.environment_rotation),
                                 settings_.environment_intensity, 0.0f);
    environment.views = glm::vec4(settings_.thickness_view_nm, settings_.speed_view, 0.0f, 0.0f);
    environment.sun_colour = glm::vec4(settings_.sun_colour, 1.0f);
    environment.flags = (settings_.ground ? 0u : gpu::kNoGround) |
                        (settings_.transparent_background ? gpu::kTransparentBackground : 0u) |
                        (settings_.unit_background ? gpu::kUnitBackground : 0u);
    const VkPipelineStageFlags2 shaders = VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
    vk::memoryBarrier(cmd, shaders, VK_ACCESS_2_UNIFORM_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
    vkCmdUpdateBuffer(cmd, environment_uniform_, 0, sizeof environment, &environment);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, shaders, VK_ACCESS_2_UNIFORM_READ_BIT);

    // The film's level of detail, the triangles each side keeps, and (in the shaded view) the
    // sun's highlight in a pass of its own per side over the triangles it can reach
    // (highlight_reach.h): the same picture for a small part of the table look-ups.
    const float pixels_per_unit = float(extent.height) / (2.0f * std::tan(0.5f * camera.fov_y));
    const uint32_t drawn_level = chooseDetailLevel(detail_, eye, pixels_per_unit, settings_.detail_error_px);
    const DetailLevels::Level& level = detail_.levels[drawn_level];
    // The far side keeps the triangles facing away from the eye, the near side those facing it
    // (the pipelines cull the others).
    const FacingRanges facing = settings_.cull_patches ? facingRanges(detail_, drawn_level, vertices_, eye)
                                                       : FacingRanges{{{level.first_index, level.index_count}},
                                                                      {{level.first_index, level.index_count}}};
    // The lit triangles are found and uploaded again only when the eye, the sun or the level
    // moved: a still view (a render's sequence, the viewer at rest) skips that host work. Where
    // the highlight reaches much of the film (coarse triangles, a sun wide enough), the film's
    // passes draw it: passes of its own would draw those triangles twice.
    // Several films are drawn film by film: the highlight's passes of their own (over all films'
    // lit triangles) would not keep that order.
    const bool several_films = film_first_patches_.size() > 1;
    const bool may_split = settings_.highlight_apart && context_.profile().highlight_apart && settings_.debug_view == 0 &&
                           !settings_.burst && !several_films;
    const LitKey lit_key{eye, settings_.sun_direction, settings_.sun_radiance, drawn_level};
    if (may_split && lit_key_ != lit_key) {
        lit_ = litTriangles(detail_, drawn_level, vertices_, normals_, eye, settings_.sun_direction, settings_.sun_radiance);
        lit_key_ = lit_key;
        lit_uploaded_ = false;
    }
    const LitTriangles& lit = lit_;
    const bool highlight_apart = may_split && 5 * (lit.far.size() + lit.near.size()) <= level.index_count;
    if (highlight_apart && !lit_uploaded_) {
        lit_uploaded_ = true;
        std::vector<uint32_t> indices = lit.far;
        indices.insert(indices.end(), lit.near.begin(), lit.near.end());
        const VkPipelineStageFlags2 index_input = VK_PIPELINE_STAGE_2_INDEX_INPUT_BIT;
        vk::memoryBarrier(cmd, index_input, VK_ACCESS_2_INDEX_READ_BIT, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
        constexpr size_t kUpdateBytes = 65536; // vkCmdUpdateBuffer's most
        const size_t bytes = indices.size() * sizeof(uint32_t);
        for (size_t at = 0; at < bytes; at += kUpdateBytes)
            vkCmdUpdateBuffer(cmd, lit_indices_, at, std::min(kUpdateBytes, bytes - at), reinterpret_cast<const char*>(indices.data()) + at);
        vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, index_input, VK_ACCESS_2_INDEX_READ_BIT);
    }

    // The background (sky.frag) shows the camera, the sun, the environment's controls and the
    // size. While they change it is drawn into each frame; once they hold still for a frame it
    // is drawn into the kept images (after the frames before have read them), which later frames
    // copy: a plain copy, where drawing the sky or even shading a copy of it into every sample
    // costs CPU drivers a good part of a frame.
    const gpu::SkyPush sky{glm::inverse(view_proj), glm::vec4(eye, 1.0f), glm::vec4(settings_.sun_direction, settings_.sun_radiance)};
    std::vector<unsigned char> key(sizeof sky + sizeof environment + sizeof extent);
    std::memcpy(key.data(), &sky, sizeof sky);
    std::memcpy(key.data() + sizeof sky, &environment, sizeof environment);
    std::memcpy(key.data() + sizeof sky + sizeof environment, &extent, sizeof extent);
    auto drawSky = [&](VkPipeline pipeline) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_->sky_layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipelines_->sky_layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof sky, &sky);
        vkCmdDraw(cmd, 3, 1, 0, 0);
    };
    const bool multisampled = msaa_samples_ != VK_SAMPLE_COUNT_1_BIT; // drawn multisampled, averaged into the target
    auto drawKept = [&](const vk::Image& image, VkPipeline pipeline) {
        vk::transition(cmd, image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        beginRendering(cmd, image.view(), VK_NULL_HANDLE, extent, wholeFrame(extent), VK_ATTACHMENT_LOAD_OP_DONT_CARE);
        drawSky(pipeline);
        vkCmdEndRendering(cmd);
        vk::transition(cmd, image, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    };
    // Where the device profile keeps no background (a GPU draws the sky faster than it copies
    // it), every frame draws it.
    const vk::DeviceProfile& profile = context_.profile();
    if (profile.keep_background && key != kept_background_key_ && key == last_background_key_) {
        kept_background_key_ = key;
        drawKept(background_, pipelines_->sky_kept);
        if (multisampled) drawKept(single_background_, pipelines_->sky_single);
    }
    last_background_key_ = key;
    const bool kept = key == kept_background_key_;
    auto copyKept = [&](const vk::Image& from, const vk::Image& to, VkRect2D area) {
        vk::transition(cmd, to, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        VkImageCopy region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffset = region.dstOffset = {area.offset.x, area.offset.y, 0};
        region.extent = {area.extent.width, area.extent.height, 1};
        vkCmdCopyImage(cmd, from.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, to.get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
        vk::transition(cmd, to, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    };

    // Droplets are the only depth the film is tested against: without them, no depth is kept.
    const bool droplets = settings_.burst && settings_.droplets > 0;
    // Multisampled, only the film's part of the frame needs the samples (the background filters
    // itself, and its samples in a pixel are equal): the rest of the target is the single-sample
    // background, and the samples are drawn and resolved in the film's bounds. Droplets fly off
    // anywhere.
    const VkRect2D area = multisampled && settings_.samples_in_film_bounds && profile.samples_in_film_bounds && !droplets
                              ? screenBounds(vertices_, view_proj, extent)
                              : wholeFrame(extent);
    const bool whole = area.extent.width == extent.width && area.extent.height == extent.height;
    // Outside the bounds the output can come from the kept background tone-mapped once, and the
    // HDR target there is not needed (whole_hdr off).
    const bool display_kept = multisampled && !whole && kept && !settings_.whole_hdr;
    // A display frame takes the film's part straight from the samples, with no resolve into the
    // HDR target (every display frame, so that its pixels do not depend on what was kept).
    const bool tone_map_samples = multisampled && !settings_.whole_hdr && pipelines_->tonemap_samples;
    if (multisampled && !whole) {
        if (display_kept) {
            vk::transition(cmd, target_->color(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        } else if (kept) {
            copyKept(single_background_, target_->color(), wholeFrame(extent));
        } else {
            vk::transition(cmd, target_->color(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
            beginRendering(cmd, target_->color().view(), VK_NULL_HANDLE, extent, wholeFrame(extent), VK_ATTACHMENT_LOAD_OP_DONT_CARE);
            drawSky(pipelines_->sky_single);
            vkCmdEndRendering(cmd);
            // The resolve, where there is one, writes over it.
            const VkPipelineStageFlags2 output = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
            vk::memoryBarrier(cmd, output, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, output, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT);
        }
    } else if (multisampled) {
        vk::transition(cmd, target_->color(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    }
    const vk::Image& drawn = multisampled ? msaa_color_ : target_->color();
    if (kept)
        copyKept(background_, drawn, area);
    else
        vk::transition(cmd, drawn, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
    // The background covers every pixel: the frame is not cleared first.
    const VkAttachmentLoadOp load = kept ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    if (multisampled) {
        vk::transition(cmd, msaa_depth_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
        beginRendering(cmd, msaa_color_.view(), msaa_depth_.view(), extent, area, load,
                       tone_map_samples ? VK_NULL_HANDLE : target_->color().view(), droplets);
    } else {
        vk::transition(cmd, target_->depth(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL);
        beginRendering(cmd, target_->color().view(), target_->depth().view(), extent, area, load, VK_NULL_HANDLE, droplets);
    }
    if (!kept) drawSky(pipelines_->sky);

    if (droplets) {
        gpu::DropletPush droplet{};
        droplet.view_proj = view_proj;
        // Three quarters of a pixel: the smallest radius drawn, per unit of distance.
        droplet.camera = glm::vec4(eye, 0.75f * 2.0f * std::tan(0.5f * camera.fov_y) / float(extent.height));
        droplet.sun = glm::vec4(settings_.sun_direction, settings_.sun_radiance);
        droplet.first = settings_.droplets; // they follow the state, one per cell
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_->droplets);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_->droplet_layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipelines_->droplet_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof droplet, &droplet);
        vkCmdDraw(cmd, 6, settings_.droplets, 0, 0);
    }

    gpu::BubblePush push{};
    push.view_proj = view_proj;
    push.camera = glm::vec4(eye, 1.0f);
    push.sun = glm::vec4(settings_.sun_direction, settings_.sun_radiance);
    push.lut_info = glm::vec4(film_.info().x, film_.info().y, film_.info().z, lut_texels_per_nm_);
    push.n = fluid_n;
    push.tess = settings_.tessellation;
    push.thickness_scale = 1.0f;
    vkCmdBindIndexBuffer(cmd, index_buffer_, 0, VK_INDEX_TYPE_UINT32);
    vkCmdSetDepthTestEnable(cmd, droplets ? VK_TRUE : VK_FALSE);
    const uint32_t view = settings_.debug_view | (settings_.burst ? gpu::kBurstDrawn : 0u);
    const BubblePipelines::Film& film = pipelines_->film(view | (highlight_apart ? gpu::kHighlightApart : 0u));
    auto drawSide = [&](VkPipeline pipeline, const std::vector<IndexRange>& ranges) {
        if (ranges.empty()) return;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_->film_layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, pipelines_->film_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                           sizeof push, &push);
        for (const IndexRange& r : ranges) vkCmdDrawIndexed(cmd, r.count, 1, r.first, 0, 0);
    };
    // Each side, then its highlight over the triangles it can reach (their indices in lit_indices_).
    auto drawHighlight = [&](VkPipeline pipeline, uint32_t first, size_t count) {
        if (count == 0) return;
        vkCmdBindIndexBuffer(cmd, lit_indices_, 0, VK_INDEX_TYPE_UINT32);
        drawSide(pipeline, {{first, uint32_t(count)}});
        vkCmdBindIndexBuffer(cmd, index_buffer_, 0, VK_INDEX_TYPE_UINT32);
    };
    const BubblePipelines::Film* highlight = highlight_apart ? &pipelines_->film(view | gpu::kHighlightOnly) : nullptr;
    if (several_films) {
        // Back to front: the films ordered by their bounding boxes' centres' distance from the eye.
        struct Drawn {
            uint32_t first, end;
            float distance;
        };
        std::vector<Drawn> films;
        for (size_t f = 0; f < film_first_patches_.size(); ++f) {
            const uint32_t first = film_first_patches_[f];
            const uint32_t end = f + 1 < film_first_patches_.size() ? film_first_patches_[f + 1] : patches_;
            glm::vec3 low(INFINITY), high(-INFINITY);
            for (uint32_t p = first; p < end && p < detail_.patch_bounds.size(); ++p) {
                const glm::vec4 b = detail_.patch_bounds[p];
                low = glm::min(low, glm::vec3(b) - b.w);
                high = glm::max(high, glm::vec3(b) + b.w);
            }
            films.push_back({first, end, glm::length(0.5f * (low + high) - eye)});
        }
        std::stable_sort(films.begin(), films.end(), [](const Drawn& a, const Drawn& b) { return a.distance > b.distance; });
        for (const Drawn& f : films) {
            drawSide(film.far_side, patchRanges(detail_, drawn_level, facing.away, f.first, f.end));
            drawSide(film.near_side, patchRanges(detail_, drawn_level, facing.towards, f.first, f.end));
        }
    } else {
        drawSide(film.far_side, facing.away);
        if (highlight) drawHighlight(highlight->far_side, 0, lit.far.size());
        drawSide(film.near_side, facing.towards);
        if (highlight) drawHighlight(highlight->near_side, uint32_t(lit.far.size()), lit.near.size());
    }
    vkCmdEndRendering(cmd);

    vk::transition(cmd, target_->color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    if (tone_map_samples)
        vk::transition(cmd, msaa_color_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    // The debug views are display colours: no exposure, no filmic curve.
    const bool debug_colours = settings_.debug_view >= 1 && settings_.debug_view <= 4;
    const gpu::TonemapPush tonemap{debug_colours ? 1.0f : settings_.exposure, debug_colours ? 1u : 0u};
    auto drawToneMap = [&](VkDescriptorSet from, VkPipeline pipeline) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_->tonemap_layout, 0, 1, &from, 0, nullptr);
        vkCmdPushConstants(cmd, pipelines_->tonemap_layout, VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof tonemap, &tonemap);
        vkCmdDraw(cmd, 3, 1, 0, 0);
    };
    if (display_kept) {
        // The kept display, made when the background or the tone map changed; the output takes
        // it outside the bounds and is tone-mapped inside them.
        std::vector<unsigned char> display_key = key;
        display_key.resize(key.size() + sizeof tonemap);
        std::memcpy(display_key.data() + key.size(), &tonemap, sizeof tonemap);
        if (display_key != kept_display_key_) {
            kept_display_key_ = std::move(display_key);
            vk::transition(cmd, single_background_, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
            vk::transition(cmd, kept_display_, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
            beginRendering(cmd, kept_display_.view(), VK_NULL_HANDLE, extent, wholeFrame(extent), VK_ATTACHMENT_LOAD_OP_DONT_CARE);
            drawToneMap(kept_display_set_, pipelines_->tonemap);
            vkCmdEndRendering(cmd);
            vk::transition(cmd, kept_display_, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
            vk::transition(cmd, single_background_, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        }
        std::vector<VkImageCopy> regions;
        for (const VkRect2D& part : outside(area, extent)) {
            VkImageCopy region{};
            region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.srcOffset = region.dstOffset = {part.offset.x, part.offset.y, 0};
            region.extent = {part.extent.width, part.extent.height, 1};
            regions.push_back(region);
        }
        vk::transition(cmd, output_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
        vkCmdCopyImage(cmd, kept_display_.get(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, output_image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                       uint32_t(regions.size()), regions.data());
        vk::transition(cmd, output_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                       VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        beginRendering(cmd, output_view, VK_NULL_HANDLE, extent, area, VK_ATTACHMENT_LOAD_OP_LOAD);
    } else {
        vk::transition(cmd, output_image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                       VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        beginRendering(cmd, output_view, VK_NULL_HANDLE, extent, wholeFrame(extent), VK_ATTACHMENT_LOAD_OP_DONT_CARE);
    }
    // The HDR target's tone-mapped over the pass's area, but where the samples give all of it;
    // then theirs over the film's bounds.
    if (!(tone_map_samples && (display_kept || whole))) drawToneMap(tonemap_set_, pipelines_->tonemap);
    if (tone_map_samples) {
        vkCmdSetScissor(cmd, 0, 1, &area);
        drawToneMap(samples_set_, pipelines_->tonemap_samples);
    }
    vkCmdEndRendering(cmd);
}

} // namespace bubble
