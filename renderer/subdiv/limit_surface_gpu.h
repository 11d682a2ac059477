#pragma once
// The limit surface evaluated on the GPU: OpenSubdiv's patch-basis GLSL in a compute shader,
// fed with the patch points and control-vertex indices of a LimitSurface. The same interface
// as LimitSurface::evaluate, over a whole set of samples at once.
#include "subdiv/limit_surface.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"

#include "common/subdiv.h"

namespace bubble {

namespace vk {
class Context;
}

struct SurfaceSample {
    int patch;
    float u, v;
};

// A fixed set of samples (e.g. the fluid's cell centres or the render tessellation), located
// in the patch table once; results land in `results()`: position, dP/du, dP/dv per sample.
class LimitSampleSet {
public:
    LimitSampleSet(vk::Context& context, const LimitSurface& surface, const std::vector<SurfaceSample>& samples);
    uint32_t size() const { return count_; }
    const vk::Buffer& records() const { return records_; }
    const vk::Buffer& results() const { return results_; }

private:
    uint32_t count_;
    vk::Buffer records_;
    vk::Buffer results_;
};

// `patches` patches at `tessellation` quads a side, (t + 1)^2 samples each, checked against the
// device before anything is allocated, as the flow checks its own (fluid/device_limits.h): the
// results' storage binding and texel view, and the dispatch's workgroups. Throws InputError
// (exit 2) naming the limit and the largest tessellation that fits.
void requireTessellationLimits(const vk::Context& context, uint64_t patches, uint32_t tessellation);

// The evaluation's layouts and pipeline, apart from its buffers (`bubble info --pipelines`
// builds them alone).
struct LimitSurfacePipeline {
    explicit LimitSurfacePipeline(vk::Context& context);
    std::vector<vk::NamedPipeline> named() const {
        return {{"subdiv.limit_surface", pipeline}, {"subdiv.patch_points", points_pipeline}};
    }

    vk::DescriptorSetLayout set_layout;
    vk::PipelineLayout layout;
    vk::Pipeline pipeline;
    // The patch points from a moved cage (patch_points.comp).
    vk::DescriptorSetLayout points_set_layout;
    vk::PipelineLayout points_layout;
    vk::Pipeline points_pipeline;
};

class GpuLimitEvaluator {
public:
    // `surface` outlives the evaluator (moveCage reads its stencils).
    GpuLimitEvaluator(vk::Context& context, const LimitSurface& surface);
    // Uploads the patch points again after the cage moved (LimitSurface::setCagePositions).
    void updatePoints(const LimitSurface& surface);
    // The cage moved (same topology): uploads its control points and makes the patch points
    // from them on the GPU (LimitSurface::patchPointStencils), in place of updatePoints. The
    // stencils go to the GPU on the first call: a surface that never moves pays nothing for them.
    void moveCage(const std::vector<glm::dvec3>& cage_positions);
    // Records the evaluation of `samples` (and a barrier making the results visible to later
    // shader reads and transfers).
    void record(VkCommandBuffer cmd, const LimitSampleSet& samples);
    // Convenience: evaluates now and reads the results back.
    std::vector<LimitPoint> evaluate(const LimitSampleSet& samples);

private:
    void preparePatchPoints(); // the stencils, cage buffer and set moveCage needs, once
    vk::Context& context_;
    const LimitSurface& surface_;
    vk::Buffer points_;
    vk::Buffer cv_indices_;
    uint32_t point_count_ = 0;
    vk::Buffer stencil_offsets_, stencil_sources_, stencil_weights_, cage_;
    LimitSurfacePipeline pipeline_;
    vk::DescriptorPool pool_;
    vk::DescriptorPool points_pool_;
    VkDescriptorSet points_set_ = VK_NULL_HANDLE;
};

} // namespace bubble
