#include "fluid/gpu_solver.h"

#include "fluid/device_limits.h"

#include "fluid/cpu_solver.h"

#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace bubble {

namespace {

constexpr const char* kShaders[] = {
    "fluid/fill_ghosts.comp", "fluid/fill_ghosts_scalar.comp", "fluid/advect.comp",
    "fluid/diffuse.comp", "fluid/divergence.comp", "fluid/residual.comp", "fluid/volume.comp",
    "fluid/finish_reduction.comp", "fluid/subtract_gradient.comp", "fluid/apply_volume.comp",
    "fluid/maccormack.comp", "fluid/multigrid_coarse_cycle.comp", "fluid/extrapolate_pressure.comp"};
// A level whose passes have at most this many items (cells and ghosts) runs within the coarse
// cycle's one workgroup: on CPU drivers a dispatch's fixed cost outweighs so little work.
constexpr uint32_t kCoarseCycleItems = 1024;
// A level pass known to run covers a level this many cells a side or more in two dispatches,
// interior cells and ghost entries: CPU drivers run a kernel that mixes them (a branch) on
// both paths for every cell.
constexpr uint32_t kSplitLevelCells = 32;

// Storage buffers first, then the uniform texel buffers the stencils read (bindings.h).
constexpr uint32_t kStorageBindings = 8;
constexpr uint32_t kTexelBindings = 15;
constexpr uint32_t kBindings = kStorageBindings + kTexelBindings;
constexpr uint32_t groupsFor(size_t items) { return uint32_t((items + BUBBLE_FLUID_WORKGROUP - 1) / BUBBLE_FLUID_WORKGROUP); }
constexpr uint32_t tilesFor(uint32_t cells) { return (cells + BUBBLE_FLUID_TILE - 1) / BUBBLE_FLUID_TILE; }

constexpr VkBufferUsageFlags kFluidBufferUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

template <typename T> vk::Buffer storage(vk::Context& context, const std::vector<T>& data) {
    if (data.empty()) {
        const std::vector<T> one(1);
        return vk::makeBuffer(context, one, kFluidBufferUsage);
    }
    return vk::makeBuffer(context, data, kFluidBufferUsage);
}

// The ghost tables are read as unsigned texels of these sizes.
static_assert(sizeof(gpu::GhostEntry) == 4 * sizeof(uint32_t) && sizeof(gpu::GhostSource) == 2 * sizeof(uint32_t));

// The reductions add within subgroups first (bindings.h).
void requireSubgroupArithmetic(const vk::Context& context) {
    VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
    VkPhysicalDeviceProperties2 properties{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &subgroup};
    vkGetPhysicalDeviceProperties2(context.physicalDevice(), &properties);
    if (!(subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) ||
        !(subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT))
        throw std::runtime_error(std::string("the surface flow needs subgroup arithmetic in compute shaders, which ") +
                                 context.properties().deviceName + " does not offer");
}

} // namespace

GpuFluidSolver::GpuFluidSolver(vk::Context& context, const FluidGrid& grid, const FluidParams& params)
    : context_(context), grid_(grid), params_(params), timer_(context, 2) {
    requireSubgroupArithmetic(context);
    requireFluidDeviceLimits(context.properties().limits, context.properties().deviceName, grid.patches, grid.n);
    const VkDevice device = context.device();
    const VkDeviceSize cells = grid.cellCount();
    const auto usage = kFluidBufferUsage;
    for (auto& b : state_) b = vk::Buffer(context, cells * sizeof(glm::vec4), usage, vk::MemoryUse::GpuOnly);
    const VkDeviceSize level_cells = grid.allLevelsCellCount();
    pressure_ = vk::Buffer(context, level_cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    pressure_b_ = vk::Buffer(context, level_cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    rhs_ = vk::Buffer(context, level_cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    pressure_previous_ = vk::Buffer(context, cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    // Coarse levels' right-hand sides come from restriction; their ghosts stay zero.
    context.submitOnce([&](VkCommandBuffer cmd) {
        for (const vk::Buffer* b : {&pressure_, &pressure_b_, &rhs_}) vkCmdFillBuffer(cmd, *b, 0, VK_WHOLE_SIZE, 0);
    });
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
    partials_ = vk::Buffer(context, 2 * partialCount() * sizeof(float), usage, vk::MemoryUse::GpuOnly); // two sums
    // Host-visible: step() reads whether the pressure solve goes on.
    control_ = vk::Buffer(context, sizeof(gpu::SolverControl), usage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                          vk::MemoryUse::Readback);

    constexpr VkFormat kVector = VK_FORMAT_R32G32B32A32_SFLOAT, kScalar = VK_FORMAT_R32_SFLOAT;
    for (int b = 0; b < kStateBuffers; ++b) state_views_[b] = vk::makeBufferView(device, state_[b], kVector);
    pressure_view_ = vk::makeBufferView(device, pressure_, kScalar);
    pressure_b_view_ = vk::makeBufferView(device, pressure_b_, kScalar);
    rhs_view_ = vk::makeBufferView(device, rhs_, kScalar);
    const std::pair<const vk::Buffer*, VkFormat> grid_arrays[kGridViews] = {
        {&cell_pos_, kVector}, {&cell_inv_, kVector}, {&cell_pu_, kVector}, {&cell_pv_, kVector}, {&face_u_, kVector},
        {&face_v_, kVector}, {&coef_, kVector}, {&edges_, VK_FORMAT_R32G32B32A32_UINT},
        {&ghosts_, VK_FORMAT_R32G32B32A32_UINT}, {&sources_, VK_FORMAT_R32G32_UINT}};
    for (size_t k = 0; k < kGridViews; ++k) grid_views_[k] = vk::makeBufferView(device, *grid_arrays[k].first, grid_arrays[k].second);

    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t b = 0; b < kBindings; ++b)
        bindings.push_back(vk::binding(b, b < kStorageBindings ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER,
                                       VK_SHADER_STAGE_COMPUTE_BIT));
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = kBindings;
    info.pBindings = bindings.data();
    VkDescriptorSetLayout raw_layout;
    VK_CHECK(vkCreateDescriptorSetLayout(device, &info, nullptr, &raw_layout));
    set_layout_ = vk::DescriptorSetLayout(device, raw_layout);
    layout_ = vk::makePipelineLayout(context, {set_layout_}, sizeof(gpu::FluidPush), VK_SHADER_STAGE_COMPUTE_BIT);
    for (int p = 0; p < kLevelPasses; ++p) pipelines_[p] = vk::makeComputePipeline(device, layout_, vk::loadShader(device, kShaders[p]));
    static_assert(std::size(kShaders) == kLevelPasses);
    const auto level_shader = vk::loadShader(device, "fluid/multigrid_level.comp");
    for (uint32_t part : {gpu::kLevelWhole, gpu::kLevelInterior, gpu::kLevelGhosts})
        for (uint32_t kind : {gpu::kMultigridSmooth, gpu::kMultigridRestrict, gpu::kMultigridProlong}) {
            vk::SpecializationConstants constants;
            constants.add(0, kind).add(1, part);
            pipelines_[levelPipe(kind, part)] = vk::makeComputePipeline(device, layout_, level_shader, &constants);
        }
    const uint32_t max_sets = 128;
    pool_ = vk::makeDescriptorPool(device, max_sets, {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kStorageBindings * max_sets},
                                                      {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, kTexelBindings * max_sets}});
    const int levels = int(grid.levels.size());
    if (levels < 2) throw std::logic_error("GpuFluidSolver: the pressure solve needs two grid levels at least");
    coarse_cycle_level_ = levels - 1;
    while (coarse_cycle_level_ > 1) {
        const uint32_t n = grid.levels[size_t(coarse_cycle_level_ - 1)].n;
        if (n * gpu::multigridRows(n) * grid.patches > kCoarseCycleItems) break;
        coarse_cycle_level_ -= 1;
    }
    setState(initialFluidState(grid, params));
}

GpuFluidSolver::~GpuFluidSolver() = default;

size_t GpuFluidSolver::gpuBytes() const {
    size_t bytes = 0;
    for (const auto& b : state_) bytes += b.size();
    for (const vk::Buffer* b : {&pressure_, &pressure_b_, &pressure_previous_, &rhs_, &cell_pos_, &cell_inv_, &cell_pu_, &cell_pv_, &face_u_,
                                &face_v_, &coef_, &edges_, &ghosts_, &sources_, &partials_, &control_})
        bytes += b->size();
    return bytes;
}

glm::uvec3 GpuFluidSolver::interiorGroups() const { return {tilesFor(grid_.n), tilesFor(grid_.n), grid_.patches}; }

uint32_t GpuFluidSolver::partialCount() const {
    const glm::uvec3 g = interiorGroups();
    return g.x * g.y * g.z;
}

int GpuFluidSolver::spare(std::initializer_list<int> used) const {
    for (int b = 0; b < kStateBuffers; ++b)
        if (std::find(used.begin(), used.end(), b) == used.end()) return b;
    throw std::logic_error("GpuFluidSolver: no spare state buffer");
}

VkDescriptorSet GpuFluidSolver::set(int in, int out, int b, int c, bool flip_pressure) {
    if (c < 0) c = b;
    const auto key = std::make_tuple(in, out, b, c, flip_pressure);
    if (auto it = sets_.find(key); it != sets_.end()) return it->second;
    const VkDescriptorSet s = vk::allocateDescriptorSet(context_.device(), pool_, set_layout_);
    const vk::Buffer* pressure_in = flip_pressure ? &pressure_b_ : &pressure_;
    const vk::Buffer* pressure_out = flip_pressure ? &pressure_ : &pressure_b_;
    const vk::Buffer* buffers[kStorageBindings] = {&state_[in], &state_[out], pressure_in, &rhs_, pressure_out,
                                                   &pressure_previous_, &partials_, &control_};
    for (uint32_t k = 0; k < kStorageBindings; ++k)
        vk::writeBufferDescriptor(context_.device(), s, k, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers[k]->descriptor());
    const VkBufferView pass_views[] = {state_views_[in], state_views_[b], state_views_[c],
                                       flip_pressure ? pressure_b_view_ : pressure_view_, rhs_view_};
    static_assert(std::size(pass_views) + kGridViews == kTexelBindings);
    uint32_t binding = kStorageBindings;
    auto writeView = [&](VkBufferView view) {
        vk::writeTexelBufferDescriptor(context_.device(), s, binding++, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, view);
    };
    for (VkBufferView view : pass_views) writeView(view);
    for (const vk::BufferView& view : grid_views_) writeView(view);
    sets_[key] = s;
    return s;
}

void GpuFluidSolver::barrier(VkCommandBuffer cmd) {
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT |
                          VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT |
                          VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT |
                          VK_ACCESS_2_TRANSFER_WRITE_BIT);
}

void GpuFluidSolver::bind(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet s, const void* push, uint32_t push_size) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[pipe]);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &s, 0, nullptr);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size, push);
}

void GpuFluidSolver::dispatch(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet s, const gpu::FluidPush& push,
                              glm::uvec3 groups) {
    dispatch(cmd, pipe, s, &push, sizeof push, groups);
}

void GpuFluidSolver::dispatch(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet s, const void* push, uint32_t push_size,
                              glm::uvec3 groups) {
    bind(cmd, pipe, s, push, push_size);
    vkCmdDispatch(cmd, std::max(groups.x, 1u), std::max(groups.y, 1u), std::max(groups.z, 1u));
    barrier(cmd);
}

void GpuFluidSolver::dispatchIndirect(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet s, const void* push,
                                      uint32_t push_size, VkDeviceSize offset) {
    bind(cmd, pipe, s, push, push_size);
    vkCmdDispatchIndirect(cmd, control_, offset);
    barrier(cmd);
}

void GpuFluidSolver::setCurrent(int buffer) {
    current_ = buffer;
    current_ghosts_filled_ = false;
}

void GpuFluidSolver::recordGhosts(VkCommandBuffer cmd, int buffer, const gpu::FluidPush& base) {
    if (buffer == current_) current_ghosts_filled_ = true;
    gpu::FluidPush push = base;
    push.mode = uint32_t(grid_.ghostCount());
    dispatch(cmd, kGhosts, set(buffer, buffer, buffer), push, glm::uvec3(groupsFor(grid_.ghostCount()), 1, 1));
}

void GpuFluidSolver::recordAdvect(VkCommandBuffer cmd, const gpu::FluidPush& base) {
    if (!current_ghosts_filled_) recordGhosts(cmd, current_, base); // the last step ends with them filled
    const int out = spare({current_});
    gpu::FluidPush push = base;
    push.mode = params_.maccormack ? 0 : 1; // forces now, or after MacCormack's correction
    dispatch(cmd, kAdvect, set(current_, out, out), push, interiorGroups());
    if (params_.maccormack) {
        recordGhosts(cmd, out, push);
        gpu::FluidPush back = push;
        back.dt = -push.dt;
        const int tilde = spare({current_, out});
        dispatch(cmd, kAdvect, set(out, tilde, tilde), back, interiorGroups());
        const int corrected = spare({current_, out, tilde});
        dispatch(cmd, kMacCormack, set(current_, corrected, out, tilde), push, interiorGroups());
        setCurrent(corrected);
        return;
    }
    setCurrent(out);
}

void GpuFluidSolver::recordDiffuse(VkCommandBuffer cmd, const gpu::FluidPush& base, const std::vector<float>& weights) {
    if (weights.empty() || base.kappa_dt == glm::vec4(0.0f)) return;
    recordGhosts(cmd, current_, base);
    // b stays; x_k-1, x_k and x_k+1 rotate through three other buffers (x_0 = b).
    const int b = current_;
    int older = b, x = b, next = spare({b});
    for (size_t sweep = 0; sweep < weights.size(); ++sweep) {
        if (sweep > 0) recordGhosts(cmd, x, base);
        gpu::FluidPush push = base;
        push.coefficient = weights[sweep];
        dispatch(cmd, kDiffuse, set(x, next, b, older), push, interiorGroups());
        older = x;
        x = next;
        next = spare({b, older, x});
    }
    setCurrent(x);
}

void GpuFluidSolver::recordProjectStart(VkCommandBuffer cmd, const gpu::FluidPush& base) {
    recordGhosts(cmd, current_, base);
    const VkDescriptorSet s = set(current_, current_, current_);
    // The first guess extrapolates the last two solves; its ghosts filled once more, then every
    // multigrid pass keeps them current. The divergence pass measures its residual too.
    gpu::FluidPush extrapolate = base;
    extrapolate.mode = uint32_t(grid_.cellCount());
    dispatch(cmd, kExtrapolate, s, extrapolate, glm::uvec3(groupsFor(grid_.cellCount()), 1, 1));
    gpu::FluidPush ghosts = base;
    ghosts.mode = uint32_t(grid_.ghostCount());
    dispatch(cmd, kGhostsScalar, s, ghosts, glm::uvec3(groupsFor(grid_.ghostCount()), 1, 1));
    dispatch(cmd, kDivergence, s, base, interiorGroups());
    gpu::FluidPush finish = base;
    finish.patches = partialCount(); // the finishing pass counts partials
    finish.mode = 0;
    dispatch(cmd, kFinish, s, finish, glm::uvec3(1));
}

void GpuFluidSolver::recordCycles(VkCommandBuffer cmd, const gpu::FluidPush& base, int cycles, bool armed) {
    const VkDescriptorSet s = set(current_, current_, current_);
    const VkDescriptorSet flipped = set(current_, current_, current_, -1, true);
    gpu::FluidPush finish = base;
    finish.patches = partialCount();
    finish.mode = 1;
    auto levelPass = [&](VkDescriptorSet set, int level, uint32_t kind) {
        const gpu::MultigridPush m = multigridPush(grid_, params_, level, kind);
        if (armed && m.n >= kSplitLevelCells) {
            dispatch(cmd, levelPipe(kind, gpu::kLevelInterior), set, &m, sizeof m, {tilesFor(m.n), tilesFor(m.n), m.patches});
            dispatch(cmd, levelPipe(kind, gpu::kLevelGhosts), set, &m, sizeof m, {groupsFor(m.patches * (4 * m.n + 4)), 1, 1});
            return;
        }
        dispatchIndirect(cmd, levelPipe(kind, gpu::kLevelWhole), set, &m, sizeof m,
                         offsetof(gpu::SolverControl, level_args) + 12 * size_t(level));
    };
    // A V-cycle (cpu_solver.cpp's vCycle, pass for pass): pressure_ holds each level's
    // iterate between stages, pressure_b_ what a pass writes before the next reads it back.
    const int coarse = coarse_cycle_level_;
    const gpu::MultigridPush coarse_cycle = multigridPush(grid_, params_, coarse, gpu::kMultigridRestrict);
    for (int cycle = 0; cycle < cycles; ++cycle) {
        levelPass(s, 0, gpu::kMultigridSmooth);
        levelPass(flipped, 0, gpu::kMultigridSmooth);
        for (int level = 1; level < coarse; ++level) {
            levelPass(s, level, gpu::kMultigridRestrict);
            levelPass(flipped, level, gpu::kMultigridSmooth);
        }
        dispatchIndirect(cmd, kCoarseCycle, s, &coarse_cycle, sizeof coarse_cycle, offsetof(gpu::SolverControl, single_args));
        for (int level = coarse - 1; level >= 0; --level) {
            levelPass(s, level, gpu::kMultigridProlong);
            levelPass(flipped, level, gpu::kMultigridSmooth);
        }
        dispatchIndirect(cmd, kResidual, s, &base, sizeof base, offsetof(gpu::SolverControl, residual_args));
        dispatchIndirect(cmd, kFinish, s, &finish, sizeof finish, offsetof(gpu::SolverControl, single_args));
    }
}

void GpuFluidSolver::recordProjectEnd(VkCommandBuffer cmd, const gpu::FluidPush& base, float drain_kappa) {
    before_projection_ = current_; // left as it is until the next step's passes
    const int out = spare({current_});
    gpu::FluidPush drain = base;
    drain.coefficient = drain_kappa;
    dispatch(cmd, kSubtract, set(current_, out, out), drain, interiorGroups());
    setCurrent(out);
}

void GpuFluidSolver::recordProject(VkCommandBuffer cmd, const gpu::FluidPush& base, float drain_kappa, int cycles) {
    recordProjectStart(cmd, base);
    recordCycles(cmd, base, cycles, false);
    recordProjectEnd(cmd, base, drain_kappa);
}

void GpuFluidSolver::recordVolume(VkCommandBuffer cmd, const gpu::FluidPush& base, bool volume_summed) {
    const VkDescriptorSet s = set(current_, current_, current_);
    if (!volume_summed) dispatch(cmd, kVolume, s, base, interiorGroups());
    gpu::FluidPush finish = base;
    finish.patches = partialCount();
    finish.mode = 2;
    dispatch(cmd, kFinish, s, finish, glm::uvec3(1));
    gpu::FluidPush apply = base;
    apply.coefficient = float(params_.evaporation);
    dispatch(cmd, kApplyVolume, s, apply, interiorGroups());
    current_ghosts_filled_ = false;
    if (params_.evaporation > 0) {
        dispatch(cmd, kVolume, s, base, interiorGroups());
        finish.mode = 3;
        dispatch(cmd, kFinish, s, finish, glm::uvec3(1));
    }
}

PassCoefficients GpuFluidSolver::coefficientsFor(const StepInput& input) const {
    FluidState host;
    host.volume_target = volume_target_;
    return passCoefficients(grid_, params_, host, input);
}

void GpuFluidSolver::recordStep(VkCommandBuffer cmd, const StepInput& input, int max_cycles) {
    const PassCoefficients c = coefficientsFor(input);
    recordBeforeProjection(cmd, c);
    recordProject(cmd, c.push, c.drain_kappa, max_cycles < 0 ? params_.max_pressure_cycles : max_cycles);
    recordAfterProjection(cmd, c);
}

void GpuFluidSolver::recordBeforeProjection(VkCommandBuffer cmd, const PassCoefficients& c) {
    recordAdvect(cmd, c.push);
    recordDiffuse(cmd, c.push, c.diffusion_weights);
}

void GpuFluidSolver::recordHostReads(VkCommandBuffer cmd) {
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

void GpuFluidSolver::recordAfterProjection(VkCommandBuffer cmd, const PassCoefficients& c) {
    recordVolume(cmd, c.push, true);
    recordGhosts(cmd, current_, c.push);
    recordHostReads(cmd); // the control buffer's figures
    steps_ += 1;
    time_ += params_.dt;
}

StepReport GpuFluidSolver::step(const StepInput& input) {
    // One V-cycle a submission while the GPU says the solve goes on (the control buffer is
    // host-visible): no cycles recorded in vain, whose empty dispatches cost on CPU drivers.
    const PassCoefficients c = coefficientsFor(input);
    const auto* control = static_cast<const gpu::SolverControl*>(control_.mapped());
    context_.submitOnce([&](VkCommandBuffer cmd) {
        timer_.reset(cmd);
        timer_.write(cmd, 0);
        recordBeforeProjection(cmd, c);
        recordProjectStart(cmd, c.push);
        recordHostReads(cmd);
    });
    while (control->single_args[0] != 0) // armed: above the tolerance and below the cap
        context_.submitOnce([&](VkCommandBuffer cmd) {
            recordCycles(cmd, c.push, 1, true);
            recordHostReads(cmd);
        });
    context_.submitOnce([&](VkCommandBuffer cmd) {
        recordProjectEnd(cmd, c.push, c.drain_kappa);
        recordAfterProjection(cmd, c);
        timer_.write(cmd, 1);
    });
    const auto t = timer_.read(2);
    last_ms_ = timer_.milliseconds(t[0], t[1]);
    if (params_.evaporation > 0) volume_target_ = control->volume_target;
    return {int(control->iterations), double(control->residual), double(control->volume)};
}

void GpuFluidSolver::runPass(FluidPass pass, const StepInput& input) {
    const PassCoefficients c = coefficientsFor(input);
    const gpu::FluidPush& push = c.push;
    context_.submitOnce([&](VkCommandBuffer cmd) {
        switch (pass) {
        case FluidPass::Ghosts: break;
        case FluidPass::Advect: recordAdvect(cmd, push); break;
        case FluidPass::Diffuse: recordDiffuse(cmd, push, c.diffusion_weights); break;
        case FluidPass::Project: recordProject(cmd, push, c.drain_kappa, params_.max_pressure_cycles); break;
        case FluidPass::Volume: recordVolume(cmd, push, false); break;
        }
        recordGhosts(cmd, current_, push);
    });
}

void GpuFluidSolver::setState(const FluidState& state) {
    if (state.cells.size() != grid_.cellCount()) throw std::invalid_argument("GpuFluidSolver::setState: wrong size");
    setCurrent(0);
    before_projection_ = -1;
    vk::upload(context_, state_[current_], state.cells.data(), state.cells.size() * sizeof(glm::vec4));
    if (state.pressure.size() != grid_.cellCount()) throw std::invalid_argument("GpuFluidSolver::setState: wrong pressure size");
    if (state.pressure_previous.size() != state.pressure.size())
        throw std::invalid_argument("GpuFluidSolver::setState: wrong previous pressure size");
    vk::upload(context_, pressure_, state.pressure.data(), state.pressure.size() * sizeof(float));
    vk::upload(context_, pressure_previous_, state.pressure_previous.data(), state.pressure_previous.size() * sizeof(float));
    volume_target_ = state.volume_target;
    steps_ = state.steps;
    time_ = state.time;
    gpu::SolverControl control{};
    if (grid_.levels.size() > BUBBLE_FLUID_MAX_LEVELS) throw std::logic_error("GpuFluidSolver: too many grid levels");
    control.levels = uint32_t(grid_.levels.size());
    for (size_t l = 0; l < grid_.levels.size(); ++l) {
        const GridLevel& level = grid_.levels[l];
        control.level_groups[l] = tilesFor(level.n);
        control.level_args[3 * l + 1] = tilesFor(gpu::multigridRows(level.n));
        control.level_args[3 * l + 2] = grid_.patches;
        control.level_layout[l] = {level.n, level.base, level.ghost_first, 0};
    }
    control.residual_groups = interiorGroups().x;
    control.residual_args[1] = interiorGroups().y;
    control.residual_args[2] = interiorGroups().z;
    control.single_args[1] = control.single_args[2] = 1;
    control.max_iterations = uint32_t(params_.max_pressure_cycles);
    control.tolerance = float(params_.residual);
    control.volume_target = float(state.volume_target);
    control.film_area = float(grid_.area);
    control.scale = 1.0f;
    vk::upload(context_, control_, &control, sizeof control);
    runPass(FluidPass::Ghosts, {}); // what is drawn before the first step has no seams
}

FluidState GpuFluidSolver::state() {
    FluidState s;
    s.cells = vk::downloadVector<glm::vec4>(context_, state_[current_]);
    s.pressure = levelZeroPressure();
    s.pressure_previous = vk::downloadVector<float>(context_, pressure_previous_);
    // Steps recorded by recordStep (all done now) leave the host's copy of the target behind.
    if (params_.evaporation > 0) volume_target_ = static_cast<const gpu::SolverControl*>(control_.mapped())->volume_target;
    s.volume_target = volume_target_;
    s.steps = steps_;
    s.time = time_;
    return s;
}

std::pair<double, double> GpuFluidSolver::divergenceBeforeAfter() {
    if (before_projection_ < 0) return {0.0, 0.0};
    // The same kernels on the CPU, over the GPU's buffers.
    return measureDivergence(grid_, vk::downloadVector<glm::vec4>(context_, state_[before_projection_]),
                             levelZeroPressure());
}

std::vector<float> GpuFluidSolver::levelZeroPressure() {
    std::vector<float> pressure(grid_.cellCount());
    vk::download(context_, pressure_, pressure.data(), pressure.size() * sizeof(float));
    return pressure;
}

} // namespace bubble
