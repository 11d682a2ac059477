#pragma once
// The burst's passes on the GPU (shaders/burst/), recorded into a command buffer (the viewer's
// frame) or submitted on their own (simulate, render, tests). The film is read from the flow
// solver's current state buffer, which stays put while the film bursts.
#include "burst/burst_engine.h"
#include "vk/buffer.h"
#include "vk/handle.h"
#include "vk/pipeline.h"

#include <map>
#include <memory>
#include <tuple>

namespace bubble {

namespace vk {
class Context;
}

// The burst's layouts and pipelines, apart from its buffers (`bubble info --pipelines` builds
// them alone), in GpuBurstEngine::Kernel's order.
struct BurstPipelines {
    static constexpr int kKernels = 6;
    explicit BurstPipelines(vk::Context& context);
    std::vector<vk::NamedPipeline> named() const; // "burst.<shader>"

    vk::DescriptorSetLayout set_layout;
    vk::PipelineLayout layout;
    vk::Pipeline kernels[kKernels];
};

class GpuBurstEngine : public BurstEngine {
public:
    GpuBurstEngine(vk::Context& context, const FluidGrid& grid);
    ~GpuBurstEngine() override;
    // The flow's state buffer the passes read the film from (it must outlive their use).
    void setFilm(const vk::Buffer& film) { film_ = &film; }

    void reset() override;
    uint32_t seed(const gpu::BurstPush& push) override;
    void subStep(const gpu::BurstPush& push) override;
    uint32_t swept() override;
    std::vector<glm::vec4> record() override;
    void geometryChanged() override;

    void recordSeed(VkCommandBuffer cmd, const gpu::BurstPush& push);
    void recordSubStep(VkCommandBuffer cmd, const gpu::BurstPush& push);
    // What the renderer draws (burst_draw.comp) into `dst` (drawBytes()): the state the film's
    // shader reads, then the droplets; made visible to the vertex and fragment stages.
    void recordDraw(VkCommandBuffer cmd, const gpu::BurstPush& push, const vk::Buffer& dst);
    // Cells the seed passes started the front in since the last reset (the host-visible count:
    // in the viewer, as of the frames that have finished).
    uint32_t seeded() const;
    static VkDeviceSize drawBytes(const FluidGrid& grid) { return 2 * grid.cellCount() * sizeof(glm::vec4); }
    // What `dst` is made with: written here, read by the film's shader as texels.
    static constexpr VkBufferUsageFlags kDrawUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

private:
    enum Kernel { Seed, Relax, Ghosts, Give, Take, Draw, KernelCount };
    static_assert(KernelCount == BurstPipelines::kKernels);
    void dispatch(VkCommandBuffer cmd, Kernel kernel, const gpu::BurstPush& push, const vk::Buffer* draw = nullptr);
    VkDescriptorSet set(int in, int out, const vk::Buffer* draw);

    vk::Context& context_;
    const FluidGrid& grid_;
    const vk::Buffer* film_ = nullptr;
    vk::Buffer records_[2], counts_, cell_pos_, cell_normal_, edges_, ghosts_, sources_;
    int current_ = 0; // the record that holds the burst
    BurstPipelines pipelines_;
    std::vector<std::unique_ptr<vk::DescriptorAllocator>> pools_;
    uint32_t sets_in_last_pool_ = 0;
    std::map<std::tuple<VkBuffer, VkBuffer, int, int>, VkDescriptorSet> sets_;
};

} // namespace bubble
