#pragma once
// The flow's compute kernels: one table names each one's shader and the storage bindings it
// writes (fluid.h), from which follow its pipeline and the barriers after its dispatches.
#include "vk/handle.h"
#include "vk/pipeline.h"

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace bubble {

namespace vk {
class Context;
}

enum class FluidKernel : uint32_t {
    Ghosts, GhostsScalar, Advect, Diffuse, Divergence, Volume, Finish, Subtract, ApplyVolume,
    MacCormack, CoarseCycle, Extrapolate, FilmOperator, FilmRestrict,
    Level, // multigrid_level.comp: 4 kinds x 3 parts of a level (levelKernel)
    MeasuredSmooth = Level + 12, // multigrid_smooth_measured.comp: 2 parts (measuredSmoothKernel)
    Aggregate = MeasuredSmooth + 2, // multigrid_aggregate.comp: 4 kinds (aggregateKernel)
    Count = Aggregate + 4
};

// The level pass of `kind` (kMultigridSmooth, ...) over `part` (kLevelWhole, ...) of a level.
FluidKernel levelKernel(uint32_t kind, uint32_t part);
// The aggregate level pass of `kind` (kMultigridSmooth, kMultigridRestrict, kMultigridGalerkin
// or kMultigridGalerkinProduct).
FluidKernel aggregateKernel(uint32_t kind);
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
    // The kernel's pipeline for FluidPush::mode `mode`: the mode's own where the kernel has one
    // per mode (another mode throws), else its one pipeline, which reads the mode; for a step
    // that adds no splats (`stirred` false), the one without their loop where the kernel adds
    // them. A multigrid level pass (from FluidKernel::Level on) has one pipeline.
    VkPipeline get(FluidKernel kernel, uint32_t mode, bool stirred = true) const;
    VkPipelineLayout layout() const { return layout_; }
    // Every pipeline, named "flow.<kernel>", with ".mode<m>" where the kernel has one per mode
    // and ".unstirred" for the one without the splats' loop.
    std::vector<vk::NamedPipeline> named() const;

private:
    vk::PipelineLayout layout_;
    vk::Pipeline pipelines_[uint32_t(FluidKernel::Count)]; // the level passes'
    std::map<std::tuple<FluidKernel, uint32_t, bool>, vk::Pipeline> pipelines_by_mode_; // (kernel, mode, stirred), before them
};

} // namespace bubble
