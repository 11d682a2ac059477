#pragma once
// The flow's compute kernels: one table names each one's shader and the storage bindings it
// writes (fluid.h), from which follow its pipeline and the barriers after its dispatches.
#include "vk/handle.h"

#include <cstdint>

namespace bubble {

namespace vk {
class Context;
}

enum class FluidKernel : uint32_t {
    Ghosts, GhostsScalar, Advect, Diffuse, Divergence, Residual, Volume, Finish, Subtract, ApplyVolume,
    MacCormack, CoarseCycle, Extrapolate, FilmOperator, FilmRestrict,
    Level, // multigrid_level.comp: 3 kinds x 3 parts of a level (levelKernel)
    Count = Level + 9
};

// The level pass of `kind` (kMultigridSmooth, ...) over `part` (kLevelWhole, ...) of a level.
FluidKernel levelKernel(uint32_t kind, uint32_t part);

// Bit b set: the kernel writes storage binding b.
uint32_t writtenBindings(FluidKernel kernel);

class FluidPipelines {
public:
    FluidPipelines(vk::Context& context, VkDescriptorSetLayout set_layout);
    VkPipeline operator[](FluidKernel kernel) const { return pipelines_[uint32_t(kernel)]; }
    VkPipelineLayout layout() const { return layout_; }

private:
    vk::PipelineLayout layout_;
    vk::Pipeline pipelines_[uint32_t(FluidKernel::Count)];
};

} // namespace bubble
