#include "fluid/fluid_pipelines.h"

#include "common/fluid.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>

namespace bubble {

namespace {

constexpr uint32_t bit(uint32_t binding) { return 1u << binding; }

struct KernelEntry {
    const char* shader;
    uint32_t writes;
    uint32_t modes = 0;   // FluidPush::mode 0 .. modes - 1 each get a pipeline of their own (and no other)
    bool columns = false; // a column pass (fluid/columns.h): the profile's columns and workgroups
    bool stirs = false;   // it adds the splats' forces: a pipeline of its own for steps without any
};

// In FluidKernel's order, up to the level passes.
constexpr KernelEntry kKernels[] = {
    {"fluid/fill_ghosts.comp", bit(BUBBLE_BINDING_STATE_IN)},
    {"fluid/fill_ghosts_scalar.comp", bit(BUBBLE_BINDING_PRESSURE)},
    {"fluid/advect.comp", bit(BUBBLE_BINDING_STATE_OUT), 3, false, true},
    {"fluid/diffuse.comp", bit(BUBBLE_BINDING_STATE_OUT), 0, true},
    {"fluid/divergence.comp", bit(BUBBLE_BINDING_RHS) | bit(BUBBLE_BINDING_PARTIALS), 2, true},
    {"fluid/volume.comp", bit(BUBBLE_BINDING_PARTIALS)},
    {"fluid/finish_reduction.comp", bit(BUBBLE_BINDING_CONTROL)},
    {"fluid/subtract_gradient.comp", bit(BUBBLE_BINDING_STATE_OUT) | bit(BUBBLE_BINDING_PARTIALS), 2, true},
    {"fluid/apply_volume.comp", bit(BUBBLE_BINDING_STATE_IN) | bit(BUBBLE_BINDING_PARTIALS), 2, true},
    {"fluid/maccormack.comp", bit(BUBBLE_BINDING_STATE_OUT), 0, false, true},
    {"fluid/multigrid_coarse_cycle.comp",
     bit(BUBBLE_BINDING_PRESSURE) | bit(BUBBLE_BINDING_PRESSURE_OUT) | bit(BUBBLE_BINDING_RHS) | bit(BUBBLE_BINDING_CONTROL)},
    {"fluid/extrapolate_pressure.comp", bit(BUBBLE_BINDING_PRESSURE) | bit(BUBBLE_BINDING_PRESSURE_PREVIOUS)},
    {"fluid/film_operator.comp", bit(BUBBLE_BINDING_OPERATOR) | bit(BUBBLE_BINDING_CELL_COEFFICIENTS), 0, true},
    {"fluid/film_restrict.comp", bit(BUBBLE_BINDING_CELL_COEFFICIENTS)},
};
static_assert(std::size(kKernels) == uint32_t(FluidKernel::Level));

constexpr uint32_t kKinds[] = {gpu::kMultigridSmooth, gpu::kMultigridRestrict, gpu::kMultigridProlong, gpu::kMultigridProlongAggregate};
constexpr uint32_t kAggregateKinds[] = {gpu::kMultigridSmooth, gpu::kMultigridRestrict, gpu::kMultigridGalerkin, gpu::kMultigridGalerkinProduct};
constexpr uint32_t kParts[] = {gpu::kLevelWhole, gpu::kLevelInterior, gpu::kLevelGhosts};

} // namespace

VkPipeline FluidPipelines::get(FluidKernel kernel, uint32_t mode, bool stirred) const {
    const uint32_t k = uint32_t(kernel);
    if (k >= uint32_t(FluidKernel::Level)) return pipelines_[k];
    const KernelEntry& entry = kKernels[k];
    if (entry.modes > 0 && mode >= entry.modes)
        throw std::logic_error(std::string(entry.shader) + " has no mode " + std::to_string(mode));
    return pipelines_by_mode_.at({kernel, entry.modes > 0 ? mode : gpu::kAnyPassMode, stirred || !entry.stirs});
}

FluidKernel levelKernel(uint32_t kind, uint32_t part) { return FluidKernel(uint32_t(FluidKernel::Level) + 4 * part + kind); }

FluidKernel aggregateKernel(uint32_t kind) {
    const auto* k = std::find(std::begin(kAggregateKinds), std::end(kAggregateKinds), kind);
    if (k == std::end(kAggregateKinds)) throw std::logic_error("no aggregate pass of kind " + std::to_string(kind));
    return FluidKernel(uint32_t(FluidKernel::Aggregate) + uint32_t(k - std::begin(kAggregateKinds)));
}

std::string fluidKernelName(FluidKernel kernel) {
    const uint32_t k = uint32_t(kernel);
    auto shaderName = [](std::string path) { return path.substr(path.find('/') + 1, path.rfind(".comp") - path.find('/') - 1); };
    if (k < uint32_t(FluidKernel::Level)) return shaderName(kKernels[k].shader);
    static const char* const kinds[] = {"smooth", "restrict", "prolong", "prolong_aggregate"};
    static const char* const parts[] = {"whole", "interior", "ghosts"};
    static const char* const aggregate_kinds[] = {"smooth", "restrict", "galerkin", "galerkin_product"};
    if (k < uint32_t(FluidKernel::MeasuredSmooth)) {
        const uint32_t index = k - uint32_t(FluidKernel::Level); // 4 part + kind (levelKernel)
        return std::string("multigrid_") + kinds[index % 4] + "_" + parts[index / 4];
    }
    if (k < uint32_t(FluidKernel::Aggregate)) return std::string("multigrid_smooth_measured_") + parts[k - uint32_t(FluidKernel::MeasuredSmooth)];
    if (k < uint32_t(FluidKernel::Count)) return std::string("multigrid_aggregate_") + aggregate_kinds[k - uint32_t(FluidKernel::Aggregate)];
    throw std::logic_error("fluidKernelName: no such kernel");
}

std::vector<vk::NamedPipeline> FluidPipelines::named() const {
    std::vector<vk::NamedPipeline> named;
    for (const auto& [key, pipeline] : pipelines_by_mode_) {
        const auto& [kernel, mode, stirred] = key;
        std::string name = "flow." + fluidKernelName(kernel);
        if (kKernels[uint32_t(kernel)].modes > 0) name += ".mode" + std::to_string(mode);
        if (!stirred) name += ".unstirred";
        named.push_back({name, pipeline});
    }
    for (uint32_t k = uint32_t(FluidKernel::Level); k < uint32_t(FluidKernel::Count); ++k)
        named.push_back({"flow." + fluidKernelName(FluidKernel(k)), pipelines_[k]});
    return named;
}

FluidKernel measuredSmoothKernel(uint32_t part) {
    if (part == gpu::kLevelGhosts) throw std::logic_error("a level's ghost entries have no residual to measure");
    return FluidKernel(uint32_t(FluidKernel::MeasuredSmooth) + (part == gpu::kLevelInterior ? 1 : 0));
}

uint32_t writtenBindings(FluidKernel kernel) {
    const uint32_t k = uint32_t(kernel);
    if (k < uint32_t(FluidKernel::Level)) return kKernels[k].writes;
    // Only restrictions store right-hand sides, but every level pipeline holds the store (its
    // kind is a specialization constant), and what a shader may write is what it writes.
    const uint32_t writes = bit(BUBBLE_BINDING_PRESSURE_OUT) | bit(BUBBLE_BINDING_RHS);
    if (k >= uint32_t(FluidKernel::Aggregate)) return writes | bit(BUBBLE_BINDING_AGGREGATES); // the Galerkin pass its entries
    return k >= uint32_t(FluidKernel::MeasuredSmooth) ? writes | bit(BUBBLE_BINDING_PARTIALS) : writes;
}

FluidPipelines::FluidPipelines(vk::Context& context, VkDescriptorSetLayout set_layout) {
    const VkDevice device = context.device();
    // Every pass's push constants fit the larger of the two structs.
    static_assert(sizeof(gpu::FluidPush) >= sizeof(gpu::MultigridPush));
    layout_ = vk::makePipelineLayout(context, {set_layout}, sizeof(gpu::FluidPush), VK_SHADER_STAGE_COMPUTE_BIT);
    // Column passes (fluid/columns.h) take the device profile's cells a column (columns.h's
    // constant 4) and workgroups of its rows of columns (bindings.h's constant 2).
    const vk::DeviceProfile& profile = context.profile();
    if (profile.column_rows < 1 || profile.column_rows > BUBBLE_FLUID_ROWS || BUBBLE_FLUID_TILE * profile.column_tile > 1024)
        throw std::logic_error(std::string("device profile ") + profile.name + ": columns out of range");
    auto columnTile = [&](vk::SpecializationConstants& constants) { constants.add(2, profile.column_tile).add(4, profile.column_rows); };
    // The coarse cycle's one workgroup: 8 x this many rows (bindings.h's constant 2).
    const uint32_t coarse_cycle_rows =
        std::min(profile.coarse_cycle_invocations, context.properties().limits.maxComputeWorkGroupInvocations) / BUBBLE_FLUID_TILE;
    if (profile.coarse_cycle_invocations % BUBBLE_FLUID_TILE != 0 || coarse_cycle_rows == 0)
        throw std::logic_error(std::string("device profile ") + profile.name + ": the coarse cycle's workgroup is not rows of 8");
    // Every pass reads the profile's way: texels or storage loads (bindings.h's constant 5).
    auto readsOf = [&](vk::SpecializationConstants& constants) { constants.add(5, uint32_t(profile.texel_reads)); };
    for (uint32_t k = 0; k < uint32_t(FluidKernel::Level); ++k) {
        const KernelEntry& entry = kKernels[k];
        const auto shader = vk::loadShader(device, entry.shader);
        // A pipeline per mode (bindings.h's kPassMode, constant 0) where the kernel has modes,
        // and per stirring (kStirred, constant 3) where it adds the splats.
        for (uint32_t mode = 0; mode < std::max(entry.modes, 1u); ++mode)
            for (bool stirred : {true, false}) {
                if (!stirred && !entry.stirs) continue;
                vk::SpecializationConstants constants;
                readsOf(constants);
                if (entry.modes > 0) constants.add(0, mode);
                if (!stirred) constants.add(3, 0u);
                if (entry.columns) columnTile(constants);
                if (FluidKernel(k) == FluidKernel::CoarseCycle) constants.add(2, coarse_cycle_rows);
                pipelines_by_mode_[{FluidKernel(k), entry.modes > 0 ? mode : gpu::kAnyPassMode, stirred}] =
                    vk::makeComputePipeline(context, layout_, shader, &constants);
            }
    }
    const auto level_shader = vk::loadShader(device, "fluid/multigrid_level.comp");
    for (uint32_t part : kParts)
        for (uint32_t kind : kKinds) {
            vk::SpecializationConstants constants;
            readsOf(constants);
            constants.add(0, kind).add(1, part);
            if (part == gpu::kLevelInterior) columnTile(constants);
            pipelines_[uint32_t(levelKernel(kind, part))] = vk::makeComputePipeline(context, layout_, level_shader, &constants);
        }
    const auto measured_shader = vk::loadShader(device, "fluid/multigrid_smooth_measured.comp");
    for (uint32_t part : {gpu::kLevelWhole, gpu::kLevelInterior}) {
        vk::SpecializationConstants constants;
        readsOf(constants);
        constants.add(1, part);
        if (part == gpu::kLevelInterior) columnTile(constants);
        pipelines_[uint32_t(measuredSmoothKernel(part))] = vk::makeComputePipeline(context, layout_, measured_shader, &constants);
    }
    const auto aggregate_shader = vk::loadShader(device, "fluid/multigrid_aggregate.comp");
    for (uint32_t kind : kAggregateKinds) {
        vk::SpecializationConstants constants;
        readsOf(constants);
        constants.add(0, kind);
        pipelines_[uint32_t(aggregateKernel(kind))] = vk::makeComputePipeline(context, layout_, aggregate_shader, &constants);
    }
}

} // namespace bubble
