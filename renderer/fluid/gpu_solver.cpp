#include "fluid/gpu_solver.h"

#include "fluid/cpu_solver.h"

#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <algorithm>
#include <cstddef>

namespace bubble {

namespace {

constexpr const char* kShaders[] = {
    "fluid/fill_ghosts.comp", "fluid/fill_ghosts_scalar.comp", "fluid/add_forces.comp", "fluid/advect.comp",
    "fluid/diffuse.comp", "fluid/divergence.comp", "fluid/pressure_sor.comp", "fluid/residual.comp",
    "fluid/volume.comp", "fluid/finish_reduction.comp", "fluid/count_sweep.comp", "fluid/subtract_gradient.comp",
    "fluid/drain.comp", "fluid/apply_volume.comp", "fluid/maccormack.comp"};

constexpr uint32_t kBindings = 18;
constexpr uint32_t groupsFor(size_t items) { return uint32_t((items + BUBBLE_FLUID_WORKGROUP - 1) / BUBBLE_FLUID_WORKGROUP); }

template <typename T> vk::Buffer storage(vk::Context& context, const std::vector<T>& data) {
    if (data.empty()) {
        const std::vector<T> one(1);
        return vk::makeBuffer(context, one, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    }
    return vk::makeBuffer(context, data, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
}

} // namespace

GpuFluidSolver::GpuFluidSolver(vk::Context& context, const FluidGrid& grid, const FluidParams& params)
    : context_(context), grid_(grid), params_(params), timer_(context, 2) {
    const VkDevice device = context.device();
    const VkDeviceSize cells = grid.cellCount();
    const auto usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    for (auto& b : state_) b = vk::Buffer(context, cells * sizeof(glm::vec4), usage, vk::MemoryUse::GpuOnly);
    pressure_ = vk::Buffer(context, cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    rhs_ = vk::Buffer(context, cells * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    cell_pos_ = storage(context, grid.cell_pos);
    cell_inv_ = storage(context, grid.cell_inv);
    cell_pu_ = storage(context, grid.cell_pu);
    cell_pv_ = storage(context, grid.cell_pv);
    face_u_ = storage(context, grid.face_u);
    face_v_ = storage(context, grid.face_v);
    corner_ = storage(context, grid.corner);
    edges_ = storage(context, grid.edges);
    ghosts_ = storage(context, grid.ghosts);
    sources_ = storage(context, grid.sources);
    partials_ = vk::Buffer(context, std::max<VkDeviceSize>(interiorGroups(), 1) * sizeof(float), usage, vk::MemoryUse::GpuOnly);
    control_ = vk::Buffer(context, sizeof(gpu::SolverControl), usage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT,
                          vk::MemoryUse::GpuOnly);

    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t b = 0; b < kBindings; ++b)
        bindings.push_back(vk::binding(b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT));
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = kBindings;
    info.pBindings = bindings.data();
    VkDescriptorSetLayout raw_layout;
    VK_CHECK(vkCreateDescriptorSetLayout(device, &info, nullptr, &raw_layout));
    set_layout_ = vk::DescriptorSetLayout(device, raw_layout);
    layout_ = vk::makePipelineLayout(context, {set_layout_}, sizeof(gpu::FluidPush), VK_SHADER_STAGE_COMPUTE_BIT);
    for (int p = 0; p < kPipeCount; ++p) {
        const auto shader = vk::loadShader(device, kShaders[p]);
        pipelines_[p] = vk::makeComputePipeline(device, layout_, shader);
    }
    const uint32_t max_sets = 128;
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindings * max_sets};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = max_sets;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &size;
    VkDescriptorPool pool;
    VK_CHECK(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool));
    pool_ = vk::DescriptorPool(device, pool);
    setState(initialFluidState(grid, params));
}

GpuFluidSolver::~GpuFluidSolver() = default;

size_t GpuFluidSolver::gpuBytes() const {
    size_t bytes = 0;
    for (const auto& b : state_) bytes += b.size();
    for (const vk::Buffer* b : {&pressure_, &rhs_, &cell_pos_, &cell_inv_, &cell_pu_, &cell_pv_, &face_u_, &face_v_,
                                &corner_, &edges_, &ghosts_, &sources_, &partials_, &control_})
        bytes += b->size();
    return bytes;
}

uint32_t GpuFluidSolver::interiorGroups() const { return groupsFor(grid_.interiorCount()); }

int GpuFluidSolver::spare(std::initializer_list<int> used) const {
    for (int b = 0; b < kStateBuffers; ++b)
        if (std::find(used.begin(), used.end(), b) == used.end()) return b;
    throw std::logic_error("GpuFluidSolver: no spare state buffer");
}

VkDescriptorSet GpuFluidSolver::set(int in, int out, int b, int c) {
    if (c < 0) c = b;
    const auto key = std::make_tuple(in, out, b, c);
    if (auto it = sets_.find(key); it != sets_.end()) return it->second;
    const VkDescriptorSet s = vk::allocateDescriptorSet(context_.device(), pool_, set_layout_);
    const vk::Buffer* buffers[kBindings] = {&state_[in], &state_[out], &pressure_, &rhs_, &cell_pos_, &cell_inv_,
                                            &cell_pu_, &cell_pv_, &face_u_, &face_v_, &corner_, &edges_,
                                            &ghosts_, &sources_, &partials_, &control_, &state_[b], &state_[c]};
    for (uint32_t k = 0; k < kBindings; ++k)
        vk::writeBufferDescriptor(context_.device(), s, k, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers[k]->descriptor());
    sets_[key] = s;
    return s;
}

void GpuFluidSolver::barrier(VkCommandBuffer cmd) {
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT |
                          VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                          VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                          VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT |
                          VK_ACCESS_2_TRANSFER_WRITE_BIT);
}

void GpuFluidSolver::dispatch(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet s, const gpu::FluidPush& push,
                              uint32_t groups) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[pipe]);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &s, 0, nullptr);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatch(cmd, std::max(groups, 1u), 1, 1);
    barrier(cmd);
}

void GpuFluidSolver::dispatchIndirect(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet s, const gpu::FluidPush& push,
                                      VkDeviceSize offset) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_[pipe]);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &s, 0, nullptr);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
    vkCmdDispatchIndirect(cmd, control_, offset);
    barrier(cmd);
}

void GpuFluidSolver::recordGhosts(VkCommandBuffer cmd, int buffer, const gpu::FluidPush& base) {
    gpu::FluidPush push = base;
    push.mode = uint32_t(grid_.ghosts.size());
    dispatch(cmd, kGhosts, set(buffer, buffer, buffer), push, groupsFor(grid_.ghosts.size()));
}

void GpuFluidSolver::recordForces(VkCommandBuffer cmd, const gpu::FluidPush& push) {
    recordGhosts(cmd, current_, push);
    dispatch(cmd, kForces, set(current_, current_, current_), push, interiorGroups());
}

void GpuFluidSolver::recordAdvect(VkCommandBuffer cmd, const gpu::FluidPush& push) {
    recordGhosts(cmd, current_, push);
    const int out = spare({current_});
    dispatch(cmd, kAdvect, set(current_, out, out), push, interiorGroups());
    if (params_.maccormack) {
        recordGhosts(cmd, out, push);
        gpu::FluidPush back = push;
        back.dt = -push.dt;
        const int tilde = spare({current_, out});
        dispatch(cmd, kAdvect, set(out, tilde, tilde), back, interiorGroups());
        const int corrected = spare({current_, out, tilde});
        dispatch(cmd, kMacCormack, set(current_, corrected, out, tilde), push, interiorGroups());
        current_ = corrected;
        return;
    }
    current_ = out;
}

void GpuFluidSolver::recordDiffuse(VkCommandBuffer cmd, const gpu::FluidPush& push) {
    if (params_.diffusion_iterations <= 0 || push.kappa_dt == glm::vec4(0.0f)) return;
    recordGhosts(cmd, current_, push);
    const int b = current_;
    const int t1 = spare({b}), t2 = spare({b, t1});
    int x = b, y = t1;
    for (int it = 0; it < params_.diffusion_iterations; ++it) {
        if (it > 0) recordGhosts(cmd, x, push);
        dispatch(cmd, kDiffuse, set(x, y, b), push, interiorGroups());
        x = y;
        y = (y == t1) ? t2 : t1;
    }
    current_ = x;
}

void GpuFluidSolver::recordProject(VkCommandBuffer cmd, const gpu::FluidPush& base) {
    recordGhosts(cmd, current_, base);
    const VkDescriptorSet s = set(current_, current_, current_);
    gpu::FluidPush push = base;
    dispatch(cmd, kDivergence, s, push, interiorGroups());
    gpu::FluidPush finish = base;
    finish.patches = interiorGroups(); // the finishing pass counts partials
    finish.mode = 0;
    dispatch(cmd, kFinish, s, finish, 1);
    gpu::FluidPush ghosts = base;
    ghosts.mode = uint32_t(grid_.ghosts.size());
    dispatch(cmd, kGhostsScalar, s, ghosts, groupsFor(grid_.ghosts.size()));
    gpu::FluidPush sor = base;
    sor.coefficient = float(sorOmega(params_, grid_.n));
    const int chunks = (params_.max_pressure_iterations + 7) / 8;
    for (int chunk = 0; chunk < chunks; ++chunk) {
        for (int it = 0; it < 8; ++it) {
            // Ghosts after every colour: across patch edges too, each update sees its neighbours' latest.
            for (uint32_t colour = 0; colour < 4; ++colour) {
                sor.mode = colour;
                dispatchIndirect(cmd, kSor, s, sor, offsetof(gpu::SolverControl, sweep_args));
                dispatchIndirect(cmd, kGhostsScalar, s, ghosts, offsetof(gpu::SolverControl, ghost_args));
            }
            dispatchIndirect(cmd, kCount, s, base, offsetof(gpu::SolverControl, count_args));
        }
        dispatch(cmd, kResidual, s, push, interiorGroups());
        finish.mode = 1;
        dispatch(cmd, kFinish, s, finish, 1);
    }
    before_projection_ = spare({current_});
    VkBufferCopy region{0, 0, state_[current_].size()};
    vkCmdCopyBuffer(cmd, state_[current_], state_[before_projection_], 1, &region);
    const int out = spare({current_, before_projection_});
    dispatch(cmd, kSubtract, set(current_, out, out), push, interiorGroups());
    current_ = out;
}

void GpuFluidSolver::recordDrain(VkCommandBuffer cmd, const gpu::FluidPush& base, float kappa) {
    if (kappa <= 0) return;
    recordGhosts(cmd, current_, base);
    gpu::FluidPush push = base;
    push.coefficient = kappa;
    const int out = spare({current_, before_projection_});
    dispatch(cmd, kDrain, set(current_, out, out), push, interiorGroups());
    current_ = out;
}

void GpuFluidSolver::recordVolume(VkCommandBuffer cmd, const gpu::FluidPush& base) {
    const VkDescriptorSet s = set(current_, current_, current_);
    dispatch(cmd, kVolume, s, base, interiorGroups());
    gpu::FluidPush finish = base;
    finish.patches = interiorGroups();
    finish.mode = 2;
    dispatch(cmd, kFinish, s, finish, 1);
    gpu::FluidPush apply = base;
    apply.coefficient = float(params_.evaporation);
    dispatch(cmd, kApplyVolume, s, apply, interiorGroups());
    if (params_.evaporation > 0) {
        dispatch(cmd, kVolume, s, base, interiorGroups());
        finish.mode = 3;
        dispatch(cmd, kFinish, s, finish, 1);
    }
}

gpu::FluidPush GpuFluidSolver::pushFor(const StepInput& input, float* drain_kappa) {
    FluidState host;
    host.volume_target = volume_target_;
    const PassCoefficients c = passCoefficients(grid_, params_, host, input);
    if (drain_kappa) *drain_kappa = c.drain_kappa;
    return c.push;
}

void GpuFluidSolver::recordStep(VkCommandBuffer cmd, const StepInput& input) {
    float kappa = 0;
    const gpu::FluidPush push = pushFor(input, &kappa);
    recordForces(cmd, push);
    recordAdvect(cmd, push);
    recordDiffuse(cmd, push);
    recordProject(cmd, push);
    recordDrain(cmd, push, kappa);
    recordVolume(cmd, push);
    recordGhosts(cmd, current_, push);
    steps_ += 1;
    time_ += params_.dt;
}

StepReport GpuFluidSolver::step(const StepInput& input) {
    context_.submitOnce([&](VkCommandBuffer cmd) {
        timer_.reset(cmd);
        timer_.write(cmd, 0);
        recordStep(cmd, input);
        timer_.write(cmd, 1);
    });
    const auto t = timer_.read(2);
    last_ms_ = timer_.milliseconds(t[0], t[1]);
    gpu::SolverControl control{};
    vk::download(context_, control_, &control, sizeof control);
    if (params_.evaporation > 0) volume_target_ = control.volume_target;
    return {int(control.iterations), double(control.residual), double(control.volume)};
}

void GpuFluidSolver::runPass(FluidPass pass, const StepInput& input) {
    float kappa = 0;
    const gpu::FluidPush push = pushFor(input, &kappa);
    context_.submitOnce([&](VkCommandBuffer cmd) {
        switch (pass) {
        case FluidPass::Ghosts: break;
        case FluidPass::Forces: recordForces(cmd, push); break;
        case FluidPass::Advect: recordAdvect(cmd, push); break;
        case FluidPass::Diffuse: recordDiffuse(cmd, push); break;
        case FluidPass::Project: recordProject(cmd, push); break;
        case FluidPass::Drain: recordDrain(cmd, push, kappa); break;
        case FluidPass::Volume: recordVolume(cmd, push); break;
        }
        recordGhosts(cmd, current_, push);
    });
}

void GpuFluidSolver::setState(const FluidState& state) {
    if (state.cells.size() != grid_.cellCount()) throw std::invalid_argument("GpuFluidSolver::setState: wrong size");
    current_ = 0;
    before_projection_ = -1;
    vk::upload(context_, state_[current_], state.cells.data(), state.cells.size() * sizeof(glm::vec4));
    vk::upload(context_, pressure_, state.pressure.data(), state.pressure.size() * sizeof(float));
    volume_target_ = state.volume_target;
    steps_ = state.steps;
    time_ = state.time;
    gpu::SolverControl control{};
    control.sweep_groups = std::max(1u, groupsFor(size_t(grid_.patches) * (grid_.n / 2) * (grid_.n / 2)));
    control.ghost_groups = std::max(1u, groupsFor(grid_.ghosts.size()));
    control.sweep_args[1] = control.sweep_args[2] = 1;
    control.ghost_args[1] = control.ghost_args[2] = 1;
    control.count_args[1] = control.count_args[2] = 1;
    control.max_iterations = uint32_t(params_.max_pressure_iterations);
    control.tolerance = float(params_.residual);
    control.volume_target = float(state.volume_target);
    control.scale = 1.0f;
    vk::upload(context_, control_, &control, sizeof control);
}

FluidState GpuFluidSolver::state() {
    FluidState s;
    s.cells = vk::downloadVector<glm::vec4>(context_, state_[current_]);
    s.pressure = vk::downloadVector<float>(context_, pressure_);
    s.volume_target = volume_target_;
    s.steps = steps_;
    s.time = time_;
    return s;
}

std::pair<double, double> GpuFluidSolver::divergenceBeforeAfter() {
    if (before_projection_ < 0) return {0.0, 0.0};
    // The same kernels on the CPU, over the GPU's buffers.
    return measureDivergence(grid_, vk::downloadVector<glm::vec4>(context_, state_[before_projection_]),
                             vk::downloadVector<float>(context_, pressure_));
}

} // namespace bubble
