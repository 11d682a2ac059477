#pragma once
// The flow's compute kernels: one table names each one's shader and the storage bindings it
// writes (fluid.h), from which follow its pipeline and the barriers after its dispatches.
#include "vk/handle.h"

#include <cstdint>
#include <map>
#include <string>

namespace bubble {

namespace vk {
class Context;
}

enum class FluidKernel : uint32_t {
    Ghosts, GhostsScalar, Advect, Diffuse, Divergence, Volume, Finish, Subtract, ApplyVolume,
    MacCormack, CoarseCycle, Extrapolate, FilmOperator, FilmRestrict,
    Level, // multigrid_level.comp: 3 kinds x 3 parts of a level (levelKernel)
    MeasuredSmooth = Level + 9, // multigrid_smooth_measured.comp: 2 parts (measuredSmoothKernel)
    Count = MeasuredSmooth + 2
};

// The level pass of `kind` (kMultigridSmooth, ...) over `part` (kLevelWhole, ...) of a level.
FluidKernel levelKernel(uint32_t kind, uint32_t part);
// The smoothing over `part` (kLevelWhole or kLevelInterior) that also sums its squared residual
// into the partials, per workgroup.
FluidKernel measuredSmoothKernel(uint32_t part);

// Its name in profiles: the shader's, and for a level pass its kind and part
// ("multigrid_smooth_interior").
std::string fluidKernelName(FluidKernel kernel);

// Bit b set: the kernel writes storage binding b.
uint32_t writtenBindings(FluidKernel kernel);

class FluidPipelines {
public:
    FluidPipelines(vk::Context& context, VkDescriptorSetLayout set_layout);
    // A kernel without modes of its own (none for those that have them).
    VkPipeline operator[](FluidKernel kernel) const { return pipelines_[uint32_t(kernel)]; }
    // The kernel's pipeline for FluidPush::mode `mode`: the mode's own where the kernel has one
    // per mode (another mode throws), else its one pipeline, which reads the mode.
    VkPipeline get(FluidKernel kernel, uint32_t mode) const;
    VkPipelineLayout layout() const { return layout_; }

private:
    vk::PipelineLayout layout_;
    vk::Pipeline pipelines_[uint32_t(FluidKernel::Count)];
    std::map<std::pair<FluidKernel, uint32_t>, vk::Pipeline> mode_pipelines_;
};

} // namespace bubble
