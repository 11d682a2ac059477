#include "subdiv/limit_surface_gpu.h"

#include "scene/input_error.h"
#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace bubble {

namespace {
std::vector<glm::vec4> toFloat4(const std::vector<glm::dvec3>& points) {
    std::vector<glm::vec4> out(points.size());
    for (size_t i = 0; i < points.size(); ++i) out[i] = glm::vec4(glm::vec3(points[i]), 1.0f);
    return out;
}
} // namespace

void requireTessellationLimits(const vk::Context& context, uint64_t patches, uint32_t tessellation) {
    const VkPhysicalDeviceLimits& limits = context.properties().limits;
    struct Need {
        const char* limit;
        uint64_t have;
        uint64_t (*need)(uint64_t samples);
    };
    const Need needs[] = {
        {"maxStorageBufferRange", limits.maxStorageBufferRange, [](uint64_t s) { return s * 3 * sizeof(glm::vec4); }},
        {"maxTexelBufferElements", limits.maxTexelBufferElements, [](uint64_t s) { return s * 3; }},
        {"maxComputeWorkGroupCount[0]", limits.maxComputeWorkGroupCount[0],
         [](uint64_t s) { return (s + BUBBLE_LIMIT_WORKGROUP - 1) / BUBBLE_LIMIT_WORKGROUP; }},
    };
    const auto samples = [&](uint64_t t) { return patches * (t + 1) * (t + 1); };
    for (const Need& need : needs) {
        const uint64_t wanted = need.need(samples(tessellation));
        if (wanted <= need.have) continue;
        uint32_t fits = tessellation;
        while (fits > 0 && need.need(samples(fits)) > need.have) --fits;
        throw InputError("the surface on " + std::to_string(patches) + " patches at --tessellation " + std::to_string(tessellation) +
                         " needs " + need.limit + " of " + std::to_string(wanted) + "; " + context.properties().deviceName +
                         " has " + std::to_string(need.have) +
                         (fits ? " (--tessellation " + std::to_string(fits) + " fits)" : " (no tessellation fits: use fewer patches)"));
    }
}

LimitSampleSet::LimitSampleSet(vk::Context& context, const LimitSurface& surface,
                               const std::vector<SurfaceSample>& samples)
    : count_(uint32_t(samples.size())) {
    std::vector<gpu::LimitSampleRecord> records(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
        const PatchLocation at = surface.locate(samples[i].patch, samples[i].u, samples[i].v);
        records[i] = {at.patch_type, at.param0, at.param1, at.cv_offset, samples[i].u, samples[i].v, 0, 0};
    }
    records_ = vk::makeBuffer(context, records, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    results_ = vk::Buffer(context, std::max<VkDeviceSize>(1, samples.size()) * 3 * sizeof(glm::vec4),
                          VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                          vk::MemoryUse::GpuOnly);
}

LimitSurfacePipeline::LimitSurfacePipeline(vk::Context& context) {
    const VkDevice device = context.device();
    const auto stage = VK_SHADER_STAGE_COMPUTE_BIT;
    set_layout = vk::makeDescriptorSetLayout(device, {vk::binding(0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage),
                                                      vk::binding(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage),
                                                      vk::binding(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage),
                                                      vk::binding(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, stage)});
    layout = vk::makePipelineLayout(context, {set_layout}, sizeof(gpu::LimitSurfacePush), stage);
    pipeline = vk::makeComputePipeline(context, layout, vk::loadShader(device, "subdiv/limit_surface.comp"));
    const auto storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    points_set_layout = vk::makeDescriptorSetLayout(device, {vk::binding(0, storage, stage), vk::binding(1, storage, stage),
                                                             vk::binding(2, storage, stage), vk::binding(3, storage, stage),
                                                             vk::binding(4, storage, stage)});
    points_layout = vk::makePipelineLayout(context, {points_set_layout}, sizeof(gpu::PatchPointsPush), stage);
    points_pipeline = vk::makeComputePipeline(context, points_layout, vk::loadShader(device, "subdiv/patch_points.comp"));
}

GpuLimitEvaluator::GpuLimitEvaluator(vk::Context& context, const LimitSurface& surface)
    : context_(context), surface_(surface), pipeline_(context) {
    updatePoints(surface);
    cv_indices_ = vk::makeBuffer(context, surface.patchControlVertexIndices(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    // Sets are written per record() from a pool reset each time: evaluation is not per frame.
    pool_ = vk::makeDescriptorPool(context.device(), 16, {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4 * 16}},
                                   VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT);
}

void GpuLimitEvaluator::preparePatchPoints() {
    if (points_set_) return;
    const VkDevice device = context_.device();
    const LimitSurface::PointStencils& stencils = surface_.patchPointStencils();
    point_count_ = uint32_t(stencils.offsets.size() - 1);
    stencil_offsets_ = vk::makeBuffer(context_, stencils.offsets, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    stencil_sources_ = vk::makeBuffer(context_, stencils.sources, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    stencil_weights_ = vk::makeBuffer(context_, std::vector<float>(stencils.weights.begin(), stencils.weights.end()),
                                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    cage_ = vk::makeBuffer(context_, toFloat4(surface_.cagePositions()), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    // The patch points' set never changes (the same buffers for every cage): written once.
    points_pool_ = vk::makeDescriptorPool(device, 1, {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 5}}, 0);
    points_set_ = vk::allocateDescriptorSet(device, points_pool_, pipeline_.points_set_layout);
    const vk::Buffer* buffers[] = {&stencil_offsets_, &stencil_sources_, &stencil_weights_, &cage_, &points_};
    for (uint32_t b = 0; b < 5; ++b)
        vk::writeBufferDescriptor(device, points_set_, b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers[b]->descriptor());
}

void GpuLimitEvaluator::moveCage(const std::vector<glm::dvec3>& cage_positions) {
    preparePatchPoints();
    const auto cage = toFloat4(cage_positions);
    if (cage.size() * sizeof(glm::vec4) != cage_.size()) throw std::invalid_argument("moveCage: wrong number of control points");
    vk::upload(context_, cage_, cage.data(), cage_.size());
    const gpu::PatchPointsPush push{point_count_};
    context_.submitOnce([&](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.points_pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.points_layout, 0, 1, &points_set_, 0, nullptr);
        vkCmdPushConstants(cmd, pipeline_.points_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (point_count_ + BUBBLE_LIMIT_WORKGROUP - 1) / BUBBLE_LIMIT_WORKGROUP, 1, 1);
        vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    });
}

void GpuLimitEvaluator::updatePoints(const LimitSurface& surface) {
    const auto points = toFloat4(surface.patchPoints());
    if (points_.size() == points.size() * sizeof(glm::vec4)) vk::upload(context_, points_, points.data(), points_.size());
    else {
        points_ = vk::makeBuffer(context_, points, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
        if (points_set_) vk::writeBufferDescriptor(context_.device(), points_set_, 4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, points_.descriptor());
    }
}

void GpuLimitEvaluator::record(VkCommandBuffer cmd, const LimitSampleSet& samples) {
    if (samples.size() == 0) return;
    const VkDevice device = context_.device();
    VK_CHECK(vkResetDescriptorPool(device, pool_, 0));
    const VkDescriptorSet set = vk::allocateDescriptorSet(device, pool_, pipeline_.set_layout);
    vk::writeBufferDescriptor(device, set, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, points_.descriptor());
    vk::writeBufferDescriptor(device, set, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cv_indices_.descriptor());
    vk::writeBufferDescriptor(device, set, 2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, samples.records().descriptor());
    vk::writeBufferDescriptor(device, set, 3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, samples.results().descriptor());
    const gpu::LimitSurfacePush push{samples.size()};
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_.layout, 0, 1, &set, 0, nullptr);
    vkCmdPushConstants(cmd, pipeline_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, (samples.size() + BUBBLE_LIMIT_WORKGROUP - 1) / BUBBLE_LIMIT_WORKGROUP, 1, 1);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_READ_BIT);
}

std::vector<LimitPoint> GpuLimitEvaluator::evaluate(const LimitSampleSet& samples) {
    context_.submitOnce([&](VkCommandBuffer cmd) { record(cmd, samples); });
    const auto raw = vk::downloadVector<glm::vec4>(context_, samples.results());
    std::vector<LimitPoint> out(samples.size());
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = {glm::dvec3(raw[3 * i]), glm::dvec3(raw[3 * i + 1]), glm::dvec3(raw[3 * i + 2])};
    return out;
}

} // namespace bubble
