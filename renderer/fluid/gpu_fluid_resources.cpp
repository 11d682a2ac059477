#include "fluid/gpu_fluid_resources.h"

#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace bubble {

namespace {

constexpr VkBufferUsageFlags kFluidBufferUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
constexpr uint32_t kTexelBindings = BUBBLE_BINDING_T_SOURCES + 1 - BUBBLE_STORAGE_BINDINGS;
constexpr uint32_t kSetsPerPool = 64;

template <typename T> vk::Buffer storage(vk::Context& context, const std::vector<T>& data) {
    if (data.empty()) {
        const std::vector<T> one(1);
        return vk::makeBuffer(context, one, kFluidBufferUsage);
    }
    return vk::makeBuffer(context, data, kFluidBufferUsage);
}

// The ghost tables are read as unsigned texels of these sizes.
static_assert(sizeof(gpu::GhostEntry) == 4 * sizeof(uint32_t) && sizeof(gpu::GhostSource) == 2 * sizeof(uint32_t));

} // namespace

GpuFluidResources::GpuFluidResources(vk::Context& context, const FluidGrid& grid, const MultigridSchedule& multigrid)
    : context_(context) {
    const VkDevice device = context.device();
    const VkDeviceSize cells = grid.cellCount(), level_cells = grid.allLevelsCellCount(), unknowns = grid.multigridUnknownCount();
    const auto usage = kFluidBufferUsage;
    for (auto& b : state) b = vk::Buffer(context, cells * BUBBLE_STATE_PLANES * sizeof(glm::vec4), usage, vk::MemoryUse::GpuOnly);
    pressure = vk::Buffer(context, unknowns * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    pressure_b = vk::Buffer(context, unknowns * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    rhs = vk::Buffer(context, unknowns * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    pressure_previous = vk::Buffer(context, cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    cell_pos_ = storage(context, grid.cell_pos);
    cell_inv_ = storage(context, grid.cell_inv);
    cell_pu_ = storage(context, grid.cell_pu);
    cell_pv_ = storage(context, grid.cell_pv);
    face_u_ = storage(context, grid.face_u);
    face_v_ = storage(context, grid.face_v);
    coef_ = storage(context, grid.coef);
    edges_ = storage(context, grid.edges);
    ghosts_ = storage(context, grid.ghosts);
    sources_ = storage(context, grid.sources);
    // Room for the most Chebyshev sweeps a coarsest solve takes (planCoarseSolve): a new
    // geometry's schedule goes to the same buffer.
    std::vector<gpu::MultigridStage> stages = multigrid.stages;
    stages.resize(multigrid.stages.size() + kMostCoarseSweeps);
    schedule = storage(context, stages);
    operator_stencils = storage(context, grid.laplacian_operator);
    aggregates = storage(context, grid.aggregates);
    cell_coefficients = vk::Buffer(context, level_cells * sizeof(glm::vec4), usage, vk::MemoryUse::GpuOnly);
    // Coarse levels' right-hand sides come from restriction; their ghosts stay zero.
    context.submitOnce([&](VkCommandBuffer cmd) {
        for (const vk::Buffer* b : {&pressure, &pressure_b, &rhs, &cell_coefficients}) vkCmdFillBuffer(cmd, *b, 0, VK_WHOLE_SIZE, 0);
    });
    // Two sums per workgroup of a pass over the interior cells (in tiles or in columns), or the
    // whole finest level.
    auto count = [](glm::uvec3 g) { return size_t(g.x) * g.y * g.z; };
    const size_t partial_groups = std::max({count(interiorGroups(grid)), count(columnGroups(grid.n, grid.patches, context.profile())),
                                            size_t(wholeFinestLevelGroups(grid))});
    // Two sums a group, for each film where the corrections' sums write (reduceFilmTotals).
    partials = vk::Buffer(context, 2 * BUBBLE_MAX_FILMS * partial_groups * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    // The host reads whether the pressure solve goes on, and the solve's figures: from the
    // buffer itself, or from a copy where the device profile keeps it in device-local memory.
    const bool control_on_device = context.profile().control_on_device;
    control = vk::Buffer(context, sizeof(gpu::SolverControl), usage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                         control_on_device ? vk::MemoryUse::GpuOnly : vk::MemoryUse::Readback);
    if (control_on_device) control_host_ = vk::Buffer(context, sizeof(gpu::SolverControl), 0, vk::MemoryUse::Readback);

    constexpr VkFormat kVector = VK_FORMAT_R32G32B32A32_SFLOAT, kScalar = VK_FORMAT_R32_SFLOAT;
    for (int b = 0; b < kStateBuffers; ++b) state_views_[b] = vk::makeBufferView(device, state[b], kVector);
    pressure_view_ = vk::makeBufferView(device, pressure, kScalar);
    pressure_b_view_ = vk::makeBufferView(device, pressure_b, kScalar);
    rhs_view_ = vk::makeBufferView(device, rhs, kScalar);
    operator_view_ = vk::makeBufferView(device, operator_stencils, kVector);
    cell_coefficients_view_ = vk::makeBufferView(device, cell_coefficients, kVector);
    const std::pair<const vk::Buffer*, VkFormat> grid_arrays[kGridViews] = {
        {&cell_pos_, kVector}, {&cell_inv_, kVector}, {&cell_pu_, kVector}, {&cell_pv_, kVector}, {&face_u_, kVector},
        {&face_v_, kVector}, {&coef_, kVector}, {&edges_, VK_FORMAT_R32G32B32A32_UINT},
        {&ghosts_, VK_FORMAT_R32G32B32A32_UINT}, {&sources_, VK_FORMAT_R32G32_UINT}};
    static_assert(BUBBLE_BINDING_T_SOURCES - BUBBLE_BINDING_T_CELL_POS + 1 == kGridViews && BUBBLE_BINDING_T_SOURCES + 1 == BUBBLE_BINDING_CONSTANTS);
    for (size_t k = 0; k < kGridViews; ++k) {
        grid_buffers_[k] = grid_arrays[k].first;
        grid_views_[k] = vk::makeBufferView(device, *grid_arrays[k].first, grid_arrays[k].second);
    }

    set_layout_ = makeFluidSetLayout(device);
}

vk::DescriptorSetLayout makeFluidSetLayout(VkDevice device) {
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t b = 0; b < BUBBLE_BINDINGS; ++b)
        bindings.push_back(vk::binding(b, b < BUBBLE_STORAGE_BINDINGS || b >= BUBBLE_BINDING_READS ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER
                                          : b < BUBBLE_BINDING_CONSTANTS                    ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                                                                            : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                                       VK_SHADER_STAGE_COMPUTE_BIT));
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = uint32_t(bindings.size());
    info.pBindings = bindings.data();
    VkDescriptorSetLayout raw_layout;
    VK_CHECK(vkCreateDescriptorSetLayout(device, &info, nullptr, &raw_layout));
    return vk::DescriptorSetLayout(device, raw_layout);
}

const gpu::SolverControl& GpuFluidResources::hostControl() const {
    return *static_cast<const gpu::SolverControl*>(control_host_.mapped() ? control_host_.mapped() : control.mapped());
}

void GpuFluidResources::copyControlForHost(VkCommandBuffer cmd) const {
    if (!control_host_.mapped()) return;
    // What the host reads: whether the solve goes on (single_args), and its figures from
    // `levels` on; at the same offsets, so hostControl() reads either buffer as the one struct.
    constexpr VkDeviceSize figures = offsetof(gpu::SolverControl, levels);
    const VkBufferCopy regions[] = {{offsetof(gpu::SolverControl, single_args), offsetof(gpu::SolverControl, single_args),
                                     sizeof(gpu::SolverControl::single_args)},
                                    {figures, figures, sizeof(gpu::SolverControl) - figures}};
    vkCmdCopyBuffer(cmd, control, control_host_, uint32_t(std::size(regions)), regions);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_HOST_READ_BIT);
}

const vk::Buffer& GpuFluidResources::storageBuffer(const Binding& b, uint32_t index) const {
    switch (index) {
    case BUBBLE_BINDING_STATE_IN: return state[b.in];
    case BUBBLE_BINDING_STATE_OUT: return state[b.out];
    case BUBBLE_BINDING_PRESSURE: return b.flip_pressure ? pressure_b : pressure;
    case BUBBLE_BINDING_RHS: return rhs;
    case BUBBLE_BINDING_PRESSURE_OUT: return b.flip_pressure ? pressure : pressure_b;
    case BUBBLE_BINDING_PRESSURE_PREVIOUS: return pressure_previous;
    case BUBBLE_BINDING_PARTIALS: return partials;
    case BUBBLE_BINDING_CONTROL: return control;
    case BUBBLE_BINDING_SCHEDULE: return schedule;
    case BUBBLE_BINDING_OPERATOR: return operator_stencils;
    case BUBBLE_BINDING_CELL_COEFFICIENTS: return cell_coefficients;
    case BUBBLE_BINDING_AGGREGATES: return aggregates;
    default: throw std::logic_error("GpuFluidResources: no storage binding " + std::to_string(index));
    }
}

VkDescriptorSet GpuFluidResources::set(const Binding& b) {
    if (auto it = sets_.find(b); it != sets_.end()) return it->second;
    const VkDevice device = context_.device();
    if (pools_.empty() || sets_in_last_pool_ == kSetsPerPool) {
        pools_.push_back(vk::makeDescriptorPool(device, kSetsPerPool,
                                                {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (BUBBLE_STORAGE_BINDINGS + kTexelBindings) * kSetsPerPool},
                                                 {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kTexelBindings * kSetsPerPool},
                                                 {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, kSetsPerPool}}));
        sets_in_last_pool_ = 0;
    }
    const VkDescriptorSet s = vk::allocateDescriptorSet(device, pools_.back(), set_layout_);
    ++sets_in_last_pool_;
    for (uint32_t k = 0; k < BUBBLE_STORAGE_BINDINGS; ++k)
        vk::writeBufferDescriptor(device, s, k, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, storageBuffer(b, k).descriptor());
    // Each texel view, and its buffer as the read-only storage binding of the same array.
    const std::pair<VkBufferView, const vk::Buffer*> pass_views[] = {
        {state_views_[b.in], &state[b.in]}, {state_views_[b.b], &state[b.b]}, {state_views_[b.c], &state[b.c]},
        b.flip_pressure ? std::pair{VkBufferView(pressure_b_view_), &pressure_b} : std::pair{VkBufferView(pressure_view_), &pressure},
        {rhs_view_, &rhs}, {operator_view_, &operator_stencils}, {cell_coefficients_view_, &cell_coefficients}};
    static_assert(std::size(pass_views) + kGridViews == kTexelBindings);
    uint32_t binding = BUBBLE_BINDING_T_STATE_IN;
    auto writeView = [&](VkBufferView view, const vk::Buffer& buffer) {
        vk::writeBufferDescriptor(device, s, binding + BUBBLE_READS_FROM_TEXELS, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffer.descriptor());
        vk::writeTexelBufferDescriptor(device, s, binding++, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, view);
    };
    for (const auto& [view, buffer] : pass_views) writeView(view, *buffer);
    for (size_t k = 0; k < kGridViews; ++k) writeView(grid_views_[k], *grid_buffers_[k]);
    vk::writeBufferDescriptor(device, s, BUBBLE_BINDING_CONSTANTS, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
                              {control, 0, offsetof(gpu::SolverControl, level_args)});
    sets_[b] = s;
    return s;
}

void GpuFluidResources::uploadSchedule(const MultigridSchedule& multigrid) {
    const VkDeviceSize size = multigrid.stages.size() * sizeof(gpu::MultigridStage);
    if (size > schedule.size()) throw std::invalid_argument("uploadSchedule: more stages than the buffer holds");
    vk::upload(context_, schedule, multigrid.stages.data(), size);
}

void GpuFluidResources::uploadGeometry(const FluidGrid& grid) {
    auto put = [&](const vk::Buffer& buffer, const auto& data) {
        const VkDeviceSize size = data.size() * sizeof(data[0]);
        if (size != buffer.size()) throw std::invalid_argument("uploadGeometry: the grid's arrays changed size (another topology)");
        vk::upload(context_, buffer, data.data(), size);
    };
    put(cell_pos_, grid.cell_pos);
    put(cell_inv_, grid.cell_inv);
    put(cell_pu_, grid.cell_pu);
    put(cell_pv_, grid.cell_pv);
    put(face_u_, grid.face_u);
    put(face_v_, grid.face_v);
    put(coef_, grid.coef);
    put(operator_stencils, grid.laplacian_operator);
    if (!grid.aggregates.empty()) put(aggregates, grid.aggregates);
}

size_t GpuFluidResources::bytes() const {
    size_t total = 0;
    for (const auto& b : state) total += b.size();
    for (const vk::Buffer* b : {&pressure, &pressure_b, &pressure_previous, &rhs, &partials, &control, &control_host_, &schedule,
                                &operator_stencils, &cell_coefficients, &aggregates, &cell_pos_,
                                &cell_inv_, &cell_pu_, &cell_pv_, &face_u_, &face_v_, &coef_, &edges_, &ghosts_, &sources_})
        total += b->size();
    return total;
}

} // namespace bubble
