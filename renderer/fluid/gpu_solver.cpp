#include "fluid/gpu_solver.h"

#include "fluid/cpu_solver.h"
#include "fluid/device_limits.h"

#include "vk/check.h"
#include "vk/context.h"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace bubble {

namespace {

// The device profile's thresholds (vk/device_profile.h), the CPU driver's values measured there:
// a level whose passes have at most coarse_cycle_items items (cells and ghosts) runs within the
// coarse cycle's one workgroup: on CPU drivers a dispatch's fixed cost outweighs so little work.
// So does one of up to coarse_cycle_ghostly_items whose ghost entries outnumber its cells (4
// cells a patch side or fewer), which a whole-level dispatch computes the pass again for at each
// source; a level of more cells than ghosts that size (the cube's 16-cell level at 64) gains
// less from that than it loses to one workgroup's single core. A coarsest level of more than
// coarse_cycle_max_items (thousands of patches) is swept by dispatches over the whole device
// instead: one workgroup would take its tens of sweeps alone. A level of split_level_cells
// interior cells or more is covered in two dispatches, interior cells and ghost entries: CPU
// drivers run a kernel that mixes them (a branch) on both paths for every cell, and a ghost
// entry of a whole-level pass computes the pass again at each of its sources (a restriction:
// the residual of every fine cell a source holds) where the ghost dispatch takes their mean.
// Below it the second dispatch's fixed cost outweighs the saving.


// The multigrid level a pass works on, where its push constants are a level's (-1: none).
int multigridLevelOf(const void* push, uint32_t push_size) {
    return push_size == sizeof(gpu::MultigridPush) ? int(static_cast<const gpu::MultigridPush*>(push)->level) : -1;
}

// Whether a level's passes are two dispatches, interior cells and ghost entries (never an
// aggregate level's).
bool splitLevel(const FluidGrid& grid, uint32_t level, const vk::DeviceProfile& profile) {
    if (level >= grid.levels.size()) return false;
    const uint32_t n = grid.levels.at(level).n;
    return grid.patches * n * n >= profile.split_level_cells;
}

// Where a pass reads what an earlier one wrote: compute shaders, through storage, texel or
// uniform views.
constexpr VkPipelineStageFlags2 kComputeStage = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkAccessFlags2 kComputeReads = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT | VK_ACCESS_2_UNIFORM_READ_BIT;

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

// The finest level whose passes (and those of every coarser level) run in the coarse cycle's
// one workgroup, at least level 1; the level count where even the coarsest is too large, or
// where aggregate levels follow (their passes are dispatches over their rows).
int coarseCycleLevel(const FluidGrid& grid, const vk::DeviceProfile& profile) {
    if (!grid.aggregate_levels.empty()) return grid.multigridLevelCount();
    auto items = [&](size_t level) { return size_t(grid.levels[level].n) * gpu::multigridRows(grid.levels[level].n) * grid.patches; };
    auto inCoarseCycle = [&](size_t level) {
        const uint32_t n = grid.levels[level].n;
        return items(level) <= (4 * n + 4 > n * n ? profile.coarse_cycle_ghostly_items : profile.coarse_cycle_items);
    };
    int level = int(grid.levels.size()) - 1;
    if (items(size_t(level)) > profile.coarse_cycle_max_items) return level + 1;
    while (level > 1 && inCoarseCycle(size_t(level - 1))) level -= 1;
    return level;
}

// The device, once it is known to take this grid (before any buffer is made for it).
vk::Context& checkedDevice(vk::Context& context, const FluidGrid& grid) {
    requireSubgroupArithmetic(context);
    requireFluidDeviceLimits(context.properties().limits, context.properties().deviceName, grid.patches, grid.n);
    return context;
}

} // namespace

GpuFluidSolver::GpuFluidSolver(vk::Context& context, const FluidGrid& grid, const FluidParams& params)
    : context_(checkedDevice(context, grid)), grid_(grid), params_(params),
      schedule_(buildMultigridSchedule(grid, coarseCycleLevel(grid, context.profile()))), resources_(context, grid, schedule_),
      pipelines_(context, resources_.setLayout()), timer_(context, 3) {
    if (size_t(grid.multigridLevelCount()) > BUBBLE_FLUID_MAX_LEVELS) throw std::logic_error("GpuFluidSolver: too many grid levels");
    const gpu::MultigridStage& last = schedule_.stages.back();
    if (last.kind != gpu::kMultigridSmooth || last.level != 0)
        throw std::logic_error("the V-cycle must end in a smoothing of the finest level: it measures the residual");
    setState(initialFluidState(grid, params));
}

GpuFluidSolver::~GpuFluidSolver() = default;

void GpuFluidSolver::geometryChanged() {
    schedule_ = buildMultigridSchedule(grid_, coarseCycleLevel(grid_, context_.profile()));
    resources_.uploadSchedule(schedule_);
    resources_.uploadGeometry(grid_);
    film_coarse_ = {};
    planes_recorded_ = false;
}

glm::uvec3 GpuFluidSolver::interiorGroups() const { return bubble::interiorGroups(grid_); }

uint32_t GpuFluidSolver::partialCount() const {
    const glm::uvec3 g = interiorGroups();
    return g.x * g.y * g.z;
}

uint32_t GpuFluidSolver::columnPartialCount() const {
    const glm::uvec3 g = columnGroups(grid_.n, grid_.patches, context_.profile());
    return g.x * g.y * g.z;
}

uint32_t GpuFluidSolver::measuredPartialCount() const {
    return splitLevel(grid_, 0, context_.profile()) ? columnPartialCount() : wholeFinestLevelGroups(grid_);
}

int GpuFluidSolver::spare(std::initializer_list<int> used) const {
    for (int b = 0; b < GpuFluidResources::kStateBuffers; ++b)
        if (std::find(used.begin(), used.end(), b) == used.end()) return b;
    throw std::logic_error("GpuFluidSolver: no spare state buffer");
}

void GpuFluidSolver::bindKernel(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const void* push,
                                uint32_t push_size) {
    const VkDescriptorSet set = resources_.set(binding);
    // A FluidPush's mode may pick a pipeline of its own, and so may a step without splats.
    const auto* fluid_push = push_size == sizeof(gpu::FluidPush) ? static_cast<const gpu::FluidPush*>(push) : nullptr;
    const VkPipeline pipeline = fluid_push ? pipelines_.get(kernel, fluid_push->mode, fluid_push->splat_count > 0)
                                           : pipelines_.get(kernel, 0);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_.layout(), 0, 1, &set, 0, nullptr);
    vkCmdPushConstants(cmd, pipelines_.layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, push_size, push);
}

void GpuFluidSolver::barrierAfter(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding) {
    VkBufferMemoryBarrier2 barriers[BUBBLE_STORAGE_BINDINGS];
    uint32_t count = 0;
    const uint32_t writes = writtenBindings(kernel);
    for (uint32_t b = 0; b < BUBBLE_STORAGE_BINDINGS; ++b) {
        if (!(writes & (1u << b))) continue;
        VkPipelineStageFlags2 dst_stage = kComputeStage;
        VkAccessFlags2 dst_access = kComputeReads;
        if (b == BUBBLE_BINDING_CONTROL) { // its dispatch arguments
            dst_stage |= VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT;
            dst_access |= VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT;
        }
        barriers[count++] = vk::bufferBarrier(resources_.storageBuffer(binding, b), kComputeStage,
                                              VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, dst_stage, dst_access);
    }
    // Later passes may write what this one read: an execution dependency (no memory one is
    // needed after reads) orders them.
    VkMemoryBarrier2 reads_before_writes{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
    reads_before_writes.srcStageMask = kComputeStage;
    reads_before_writes.dstStageMask = kComputeStage;
    VkDependencyInfo dependency{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
    dependency.memoryBarrierCount = 1;
    dependency.pMemoryBarriers = &reads_before_writes;
    dependency.bufferMemoryBarrierCount = count;
    dependency.pBufferMemoryBarriers = barriers;
    vkCmdPipelineBarrier2(cmd, &dependency);
}

void GpuFluidSolver::dispatch(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const void* push,
                              uint32_t push_size, glm::uvec3 groups) {
    bindKernel(cmd, kernel, binding, push, push_size);
    vkCmdDispatch(cmd, std::max(groups.x, 1u), std::max(groups.y, 1u), std::max(groups.z, 1u));
    barrierAfter(cmd, kernel, binding);
    if (profiling_submission_) markProfile(cmd, kernel, multigridLevelOf(push, push_size));
}

void GpuFluidSolver::dispatchIndirect(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const void* push,
                                      uint32_t push_size, VkDeviceSize offset) {
    bindKernel(cmd, kernel, binding, push, push_size);
    vkCmdDispatchIndirect(cmd, resources_.control, offset);
    barrierAfter(cmd, kernel, binding);
    if (profiling_submission_) markProfile(cmd, kernel, multigridLevelOf(push, push_size));
}

glm::uvec3 GpuFluidSolver::endGroups(uint32_t shape) const {
    switch (shape) {
    case gpu::kEndColumns: return columnGroups(grid_.n, grid_.patches, context_.profile());
    case gpu::kEndInterior: return interiorGroups();
    case gpu::kEndGhosts: return {groupsFor(grid_.ghostCount()), 1, 1};
    default: return {1, 1, 1};
    }
}

void GpuFluidSolver::dispatchEnd(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const gpu::FluidPush& push,
                                 uint32_t shape, bool gated) {
    if (!gated) return dispatch(cmd, kernel, binding, push, endGroups(shape));
    recording_gate_ = kGatedEnd;
    dispatchIndirect(cmd, kernel, binding, &push, sizeof push,
                     offsetof(gpu::SolverControl, end_args) + sizeof(uint32_t) * 3 * shape);
    recording_gate_ = kUngated;
}

void GpuFluidSolver::setProfiling(bool on) {
    if (on && !profile_timer_) profile_timer_ = std::make_unique<vk::GpuTimer>(context_, kProfileQueries);
    profile_totals_.clear();
    profiled_steps_ = 0;
    profiling_ = on;
}

void GpuFluidSolver::beginProfiledSubmission(VkCommandBuffer cmd) {
    if (!profiling_) return;
    profile_marks_.clear();
    profile_timer_->reset(cmd);
    profile_timer_->write(cmd, 0);
    profiling_submission_ = true;
}

void GpuFluidSolver::markProfile(VkCommandBuffer cmd, FluidKernel kernel, int level) {
    // A submission holds at most kMaxCyclesPerSubmission V-cycles: far fewer dispatches.
    if (profile_marks_.size() + 1 >= kProfileQueries) throw std::logic_error("GpuFluidSolver: too many dispatches to profile");
    profile_marks_.push_back({kernel, level, recording_gate_, rebuilding_stale_levels_});
    profile_timer_->write(cmd, uint32_t(profile_marks_.size()));
}

void GpuFluidSolver::collectProfile(bool end_ran) {
    if (!profiling_submission_) return;
    profiling_submission_ = false;
    if (profile_marks_.empty()) return;
    const std::vector<uint64_t> t = profile_timer_->read(uint32_t(profile_marks_.size() + 1));
    const gpu::SolverControl* control = &resources_.hostControl();
    const int cycles_ran = int(control->iterations);
    for (size_t k = 0; k < profile_marks_.size(); ++k) {
        const ProfileMark& mark = profile_marks_[k];
        if (mark.gate >= cycles_ran || (mark.gate == kGatedEnd && !end_ran) ||
            (mark.stale_rebuild && int(control->film_rebuilt) != mark.gate))
            continue;
        auto& [ms, dispatches] = profile_totals_[{mark.kernel, mark.level}];
        ms += profile_timer_->milliseconds(t[k], t[k + 1]);
        dispatches += 1;
    }
}

std::vector<GpuFluidSolver::PassTime> GpuFluidSolver::passTimes() const {
    std::vector<PassTime> times;
    for (const auto& [key, total] : profile_totals_) times.push_back({fluidKernelName(key.first), key.second, total.first, total.second});
    std::sort(times.begin(), times.end(), [](const PassTime& a, const PassTime& b) { return a.milliseconds > b.milliseconds; });
    return times;
}

void GpuFluidSolver::recordHandOff(VkCommandBuffer cmd) {
    vk::memoryBarrier(cmd, kComputeStage, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
                          VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                      VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_HOST_READ_BIT);
    resources_.copyControlForHost(cmd);
}

void GpuFluidSolver::recordCopyForDrawing(VkCommandBuffer cmd, const vk::Buffer& dst) {
    // Plane 0 (velocity, thickness) is what the film is drawn from.
    const vk::Buffer& src = currentState();
    const VkDeviceSize bytes = grid_.cellCount() * sizeof(glm::vec4);
    if (dst.size() < bytes) throw std::logic_error("GpuFluidSolver: the drawing copy's buffer is too small");
    VkBufferMemoryBarrier2 before = vk::bufferBarrier(src, kComputeStage, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    vk::bufferBarriers(cmd, &before, 1);
    const VkBufferCopy region{0, 0, bytes};
    vkCmdCopyBuffer(cmd, src, dst, 1, &region);
    VkBufferMemoryBarrier2 after = vk::bufferBarrier(dst, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                     VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                                     VK_ACCESS_2_SHADER_READ_BIT); // storage (droplets) and texels (the film)
    vk::bufferBarriers(cmd, &after, 1);
}

void GpuFluidSolver::recordPlaneCoefficients(VkCommandBuffer cmd, const PassCoefficients& c) {
    // Only when they change (the parameters did): two barriers a step cost on CPU drivers.
    if (planes_recorded_ && std::memcmp(&recorded_planes_, &c.planes, sizeof c.planes) == 0 &&
        std::memcmp(&recorded_film_, &c.film, sizeof c.film) == 0 && std::memcmp(&recorded_air_, &c.air, sizeof c.air) == 0)
        return;
    recorded_planes_ = c.planes;
    recorded_film_ = c.film;
    recorded_air_ = c.air;
    planes_recorded_ = true;
    // In the command stream, not through the mapping: frames in flight may still read the last
    // coefficients. After the passes before it have read and written the control buffer.
    VkBufferMemoryBarrier2 before = vk::bufferBarrier(resources_.control, kComputeStage | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                                                      VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                                                      VK_ACCESS_2_TRANSFER_WRITE_BIT);
    vk::bufferBarriers(cmd, &before, 1);
    vkCmdUpdateBuffer(cmd, resources_.control, offsetof(gpu::SolverControl, planes), sizeof c.planes, c.planes.data());
    vkCmdUpdateBuffer(cmd, resources_.control, offsetof(gpu::SolverControl, film), sizeof c.film, &c.film);
    vkCmdUpdateBuffer(cmd, resources_.control, offsetof(gpu::SolverControl, air_waves), sizeof c.air, c.air.data());
    VkBufferMemoryBarrier2 barrier = vk::bufferBarrier(resources_.control, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                                       kComputeStage | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                                                       kComputeReads | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT);
    vk::bufferBarriers(cmd, &barrier, 1);
}

void GpuFluidSolver::restore(const RecordingCursor& c) {
    current_ = c.current;
    before_projection_ = c.before_projection;
    current_ghosts_filled_ = c.ghosts_filled;
    steps_ = c.steps;
    time_ = c.time;
}

void GpuFluidSolver::setCurrent(int buffer) {
    current_ = buffer;
    current_ghosts_filled_ = false;
}

void GpuFluidSolver::recordGhosts(VkCommandBuffer cmd, int buffer, const gpu::FluidPush& base, bool gated) {
    if (buffer == current_) current_ghosts_filled_ = true;
    gpu::FluidPush push = base;
    push.mode = uint32_t(grid_.ghostCount());
    dispatchEnd(cmd, FluidKernel::Ghosts, passBinding(buffer, buffer, buffer), push, gpu::kEndGhosts, gated);
}

void GpuFluidSolver::recordAdvect(VkCommandBuffer cmd, const gpu::FluidPush& base) {
    if (!current_ghosts_filled_) recordGhosts(cmd, current_, base); // the last step ends with them filled
    const int out = spare({current_});
    gpu::FluidPush push = base;
    push.mode = params_.maccormack ? 0 : forcesMode(params_); // forces now, or after MacCormack's correction
    dispatch(cmd, FluidKernel::Advect, passBinding(current_, out, out), push, interiorGroups());
    if (params_.maccormack) {
        recordGhosts(cmd, out, push);
        gpu::FluidPush back = push;
        back.dt = -push.dt;
        const int tilde = spare({current_, out});
        dispatch(cmd, FluidKernel::Advect, passBinding(out, tilde, tilde), back, interiorGroups());
        const int corrected = spare({current_, out, tilde});
        gpu::FluidPush correct = push;
        correct.mode = forcesMode(params_);
        dispatch(cmd, FluidKernel::MacCormack, passBinding(current_, corrected, out, tilde), correct, interiorGroups());
        setCurrent(corrected);
        return;
    }
    setCurrent(out);
}

void GpuFluidSolver::recordDiffuse(VkCommandBuffer cmd, const PassCoefficients& c) {
    const gpu::FluidPush& base = c.push;
    const std::vector<float>& weights = c.diffusion_weights;
    if (weights.empty()) return;
    recordGhosts(cmd, current_, base);
    // b stays; x_k-1, x_k and x_k+1 rotate through three other buffers (x_0 = b).
    const int b = current_;
    int older = b, x = b, next = spare({b});
    for (size_t sweep = 0; sweep < weights.size(); ++sweep) {
        if (sweep > 0) recordGhosts(cmd, x, base);
        gpu::FluidPush push = base;
        push.coefficient = weights[sweep];
        dispatch(cmd, FluidKernel::Diffuse, passBinding(x, next, b, older), push, columnGroups(grid_.n, grid_.patches, context_.profile()));
        older = x;
        x = next;
        next = spare({b, older, x});
    }
    setCurrent(x);
}

void GpuFluidSolver::recordProjectStart(VkCommandBuffer cmd, const gpu::FluidPush& base) {
    cycles_recorded_ = 0;
    recordGhosts(cmd, current_, base);
    // The first guess extrapolates the last two solves; its ghosts filled once more, then every
    // multigrid pass keeps them current. The divergence pass measures its residual too.
    gpu::FluidPush extrapolate = base;
    extrapolate.mode = uint32_t(grid_.cellCount());
    dispatch(cmd, FluidKernel::Extrapolate, onCurrent(), extrapolate, glm::uvec3(groupsFor(grid_.cellCount()), 1, 1));
    gpu::FluidPush ghosts = base;
    ghosts.mode = uint32_t(grid_.ghostCount());
    dispatch(cmd, FluidKernel::GhostsScalar, onCurrent(), ghosts, glm::uvec3(groupsFor(grid_.ghostCount()), 1, 1));
    const bool film = params_.model == FilmModel::Chemomechanical;
    const bool own_coarse_levels = film && recordFilmOperator(cmd) == FilmCoarseLevels::Restrict;
    gpu::FluidPush rhs = base;
    rhs.mode = film ? 1 : 0;
    dispatch(cmd, FluidKernel::Divergence, onCurrent(), rhs, columnGroups(grid_.n, grid_.patches, context_.profile()));
    gpu::FluidPush finish = base;
    finish.patches = columnPartialCount(); // the finishing pass counts partials
    finish.mode = 0;
    finish.coefficient = own_coarse_levels ? 1.0f : 0.0f; // nothing for the solve to rebuild
    dispatch(cmd, FluidKernel::Finish, onCurrent(), finish, glm::uvec3(1));
}

// The film's operator from the state (its ghosts filled): the grid's, then what FilmCoarseLevels
// says of the coarser levels: each one's coefficients restricted, and its operator
// (film_kernels.h).
FilmCoarseLevels::Work GpuFluidSolver::recordFilmOperator(VkCommandBuffer cmd) {
    const FilmCoarseLevels::Work work = film_coarse_.next(steps_);
    recordFilmLevel(cmd, 0, false, false);
    if (work != FilmCoarseLevels::Keep)
        for (uint32_t l = 1; l < uint32_t(grid_.multigridLevelCount()); ++l) recordFilmLevel(cmd, l, work == FilmCoarseLevels::Restrict, false);
    return work;
}

glm::uvec3 GpuFluidSolver::filmGroups(uint32_t pass, uint32_t level) const {
    if (level >= grid_.levels.size()) { // an aggregate level: level 0's A P, then its Galerkin entries
        const uint32_t a = level - uint32_t(grid_.levels.size());
        const uint32_t entries = pass == 0 ? grid_.aggregates.at(gpu::kAggregateHeader * a + gpu::kAggregateProductEntries)
                                           : grid_.aggregate_levels.at(a).entries;
        return glm::uvec3(groupsFor(entries), 1, 1);
    }
    const uint32_t n = grid_.levels.at(level).n;
    return pass == 0 ? glm::uvec3(tilesFor(n), tilesFor(gpu::multigridRows(n)), grid_.patches)
                     : columnGroups(n + 1, grid_.patches, context_.profile()); // the operator's cells: x, y in [0, n]
}

// An aggregate level's operator is its Galerkin pass, from the finer level's.
void GpuFluidSolver::recordFilmLevel(VkCommandBuffer cmd, uint32_t level, bool restricted, bool gated) {
    const gpu::MultigridPush m = multigridPush(grid_, params_, int(level), level == 0 ? gpu::kMultigridSmooth : gpu::kMultigridRestrict);
    if (level >= grid_.levels.size()) {
        for (uint32_t index : {0u, 1u}) {
            if (filmGroups(index, level).x == 0) continue; // no A P below level 0
            const FluidKernel galerkin = aggregateKernel(index == 0 ? gpu::kMultigridGalerkinProduct : gpu::kMultigridGalerkin);
            if (gated)
                dispatchIndirect(cmd, galerkin, onCurrent(), &m, sizeof m,
                                 offsetof(gpu::SolverControl, film_args) + sizeof(uint32_t) * gpu::filmArgsIndex(index, level));
            else
                dispatch(cmd, galerkin, onCurrent(), &m, sizeof m, filmGroups(index, level));
        }
        return;
    }
    auto pass = [&](FluidKernel kernel, uint32_t index) {
        if (gated)
            dispatchIndirect(cmd, kernel, onCurrent(), &m, sizeof m,
                             offsetof(gpu::SolverControl, film_args) + sizeof(uint32_t) * gpu::filmArgsIndex(index, level));
        else
            dispatch(cmd, kernel, onCurrent(), &m, sizeof m, filmGroups(index, level));
    };
    if (restricted) pass(FluidKernel::FilmRestrict, 0);
    pass(FluidKernel::FilmOperator, 1);
}

// One stage of the V-cycle schedule as level dispatches, gated by the control buffer's
// arguments (zero groups once the solve has converged).
// The cycle's last stage (a smoothing of the finest level) also sums its residual where
// `measured`.
void GpuFluidSolver::recordStage(VkCommandBuffer cmd, const gpu::MultigridStage& stage, bool measured) {
    Binding binding = onCurrent();
    binding.flip_pressure = (stage.flags & gpu::kStageFlipped) != 0;
    gpu::MultigridPush m = multigridPush(grid_, params_, int(stage.level), stage.kind);
    m.weight = stage.weight;
    m.stage_flags = stage.flags;
    auto gated = [&](uint32_t part) {
        const FluidKernel kernel = stage.level >= grid_.levels.size() ? aggregateKernel(stage.kind)
                                   : measured && part != gpu::kLevelGhosts ? measuredSmoothKernel(part)
                                                                           : levelKernel(stage.kind, part);
        dispatchIndirect(cmd, kernel, binding, &m, sizeof m,
                         offsetof(gpu::SolverControl, level_args) + sizeof(uint32_t) * gpu::levelArgsIndex(part, stage.level));
    };
    if (splitLevel(grid_, stage.level, context_.profile())) {
        gated(gpu::kLevelInterior);
        gated(gpu::kLevelGhosts);
    } else {
        gated(gpu::kLevelWhole);
    }
}

void GpuFluidSolver::recordCycles(VkCommandBuffer cmd, const gpu::FluidPush& base, int cycles) {
    const auto& stages = schedule_.stages;
    gpu::FluidPush finish = base;
    finish.patches = measuredPartialCount(); // the last stage's workgroups
    finish.mode = 1;
    gpu::MultigridPush coarse{};
    if (schedule_.coarse_count > 0) {
        coarse = multigridPush(grid_, params_, schedule_.coarse_level, gpu::kMultigridRestrict);
        coarse.stage_first = schedule_.coarse_first;
        coarse.stage_count = schedule_.coarse_count;
    }
    auto stage = [&](size_t s) { recordStage(cmd, stages[s], s + 1 == stages.size()); };
    const bool film = params_.model == FilmModel::Chemomechanical;
    for (int cycle = 0; cycle < cycles; ++cycle) {
        recording_gate_ = cycles_recorded_;
        if (film && cycles_recorded_ > 0) { // where the last cycle found the film's coarser levels stale
            rebuilding_stale_levels_ = true;
            for (uint32_t l = 1; l < uint32_t(grid_.multigridLevelCount()); ++l) recordFilmLevel(cmd, l, true, true);
            rebuilding_stale_levels_ = false;
        }
        ++cycles_recorded_;
        for (uint32_t s = 0; s < schedule_.coarse_first; ++s) stage(s); // all of them where there is no coarse cycle
        if (schedule_.coarse_count > 0)
            dispatchIndirect(cmd, FluidKernel::CoarseCycle, onCurrent(), &coarse, sizeof coarse, offsetof(gpu::SolverControl, single_args));
        for (size_t s = schedule_.coarse_first + schedule_.coarse_count; s < stages.size(); ++s) stage(s);
        dispatchIndirect(cmd, FluidKernel::Finish, onCurrent(), &finish, sizeof finish, offsetof(gpu::SolverControl, single_args));
    }
    recording_gate_ = kUngated;
}

void GpuFluidSolver::recordProjectEnd(VkCommandBuffer cmd, const PassCoefficients& c, bool gated) {
    before_projection_ = current_; // left as it is until the next step's passes
    const int out = spare({current_});
    gpu::FluidPush drain = c.push;
    drain.coefficient = c.drain_kappa;
    drain.mode = params_.model == FilmModel::Chemomechanical ? 1 : 0;
    dispatchEnd(cmd, FluidKernel::Subtract, passBinding(current_, out, out), drain, gpu::kEndColumns, gated);
    setCurrent(out);
}

void GpuFluidSolver::recordProject(VkCommandBuffer cmd, const PassCoefficients& c, int cycles) {
    recordProjectStart(cmd, c.push);
    recordCycles(cmd, c.push, cycles);
    recordProjectEnd(cmd, c);
}

void GpuFluidSolver::recordVolume(VkCommandBuffer cmd, const gpu::FluidPush& base, bool volume_summed, bool gated) {
    if (!volume_summed) dispatchEnd(cmd, FluidKernel::Volume, onCurrent(), base, gpu::kEndInterior, gated);
    gpu::FluidPush finish = base;
    finish.patches = volume_summed ? columnPartialCount() : partialCount(); // the film's update's, or the volume pass's
    finish.mode = 2;
    dispatchEnd(cmd, FluidKernel::Finish, onCurrent(), finish, gpu::kEndSingle, gated);
    gpu::FluidPush apply = base;
    const bool evaporating = anyEvaporation(params_); // each film's rate is in the control buffer
    apply.mode = evaporating ? 1 : 0; // then it sums the new volume, the next step's target
    dispatchEnd(cmd, FluidKernel::ApplyVolume, onCurrent(), apply, gpu::kEndColumns, gated);
    current_ghosts_filled_ = false;
    if (evaporating) {
        finish.patches = columnPartialCount(); // apply_volume's
        finish.mode = 3;
        dispatchEnd(cmd, FluidKernel::Finish, onCurrent(), finish, gpu::kEndSingle, gated);
    }
}

PassCoefficients GpuFluidSolver::coefficientsFor(const StepInput& input) const {
    FluidState host;
    host.volume_targets = volume_targets_;
    host.time = time_;
    return passCoefficients(grid_, params_, host, input);
}

void GpuFluidSolver::recordStep(VkCommandBuffer cmd, const StepInput& input, int max_cycles) {
    // The last frame copied its state for drawing: that copy reads before this step writes.
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, 0, kComputeStage, 0);
    const PassCoefficients c = coefficientsFor(input);
    recordBeforeProjection(cmd, c);
    recordProject(cmd, c, max_cycles < 0 ? params_.max_pressure_cycles : max_cycles);
    recordAfterProjection(cmd, c);
}

void GpuFluidSolver::recordBeforeProjection(VkCommandBuffer cmd, const PassCoefficients& c) {
    recordPlaneCoefficients(cmd, c);
    recordAdvect(cmd, c.push);
    recordDiffuse(cmd, c);
}

void GpuFluidSolver::recordAfterProjection(VkCommandBuffer cmd, const PassCoefficients& c, bool gated) {
    recordVolume(cmd, c.push, true, gated);
    recordGhosts(cmd, current_, c.push, gated);
    recordHandOff(cmd); // the state for drawing, the control buffer's figures for the host
    steps_ += 1;
    time_ += params_.dt;
}

StepReport GpuFluidSolver::step(const StepInput& input) {
    // One submission a step where it can be: the V-cycles the last step needed and one more,
    // each gated by the GPU's convergence check, then the projection's end, gated to run once
    // they have stopped. Where they have not (the solve needs more cycles than that), the end
    // did nothing: the cycles go on one a submission while the GPU says the solve goes on (the
    // host reads that in GpuFluidResources::hostControl), and the end follows. A submission's
    // round trip leaves the device idle; a recorded cycle the GPU skips costs only its empty
    // dispatches.
    const PassCoefficients c = coefficientsFor(input);
    const gpu::SolverControl* control = &resources_.hostControl();
    const int first_batch = std::clamp(last_cycles_ + 1, 2, kMaxCyclesPerSubmission);
    RecordingCursor before_end{};
    context_.submitOnce([&](VkCommandBuffer cmd) {
        timer_.reset(cmd);
        timer_.write(cmd, 0);
        beginProfiledSubmission(cmd);
        recordBeforeProjection(cmd, c);
        recordProjectStart(cmd, c.push);
        recordCycles(cmd, c.push, first_batch);
        before_end = cursor();
        recordProjectEnd(cmd, c, true);
        recordAfterProjection(cmd, c, true);
        timer_.write(cmd, 1);
    });
    const bool end_ran = control->single_args[0] == 0; // the cycles stopped (armed: above the tolerance, below the cap)
    collectProfile(end_ran);
    uint32_t last_query = 1;
    if (!end_ran) {
        restore(before_end);
        do {
            context_.submitOnce([&](VkCommandBuffer cmd) {
                beginProfiledSubmission(cmd);
                recordCycles(cmd, c.push, 1);
                recordHandOff(cmd);
            });
            collectProfile();
        } while (control->single_args[0] != 0);
        context_.submitOnce([&](VkCommandBuffer cmd) {
            beginProfiledSubmission(cmd);
            recordProjectEnd(cmd, c);
            recordAfterProjection(cmd, c);
            timer_.write(cmd, 2);
        });
        collectProfile();
        last_query = 2;
    }
    if (profiling_) ++profiled_steps_;
    const auto t = timer_.read(last_query + 1);
    last_ms_ = timer_.milliseconds(t[0], t[last_query]);
    last_cycles_ = int(control->iterations);
    if (anyEvaporation(params_)) readFilmTargets(*control);
    double volume = 0;
    for (uint32_t f = 0; f < control->film_count; ++f) volume += double(control->films[f].volume);
    return {int(control->iterations), double(control->residual), volume};
}

void GpuFluidSolver::runPass(FluidPass pass, const StepInput& input) {
    const PassCoefficients c = coefficientsFor(input);
    const gpu::FluidPush& push = c.push;
    context_.submitOnce([&](VkCommandBuffer cmd) {
        recordPlaneCoefficients(cmd, c);
        switch (pass) {
        case FluidPass::Ghosts: break;
        case FluidPass::Advect: recordAdvect(cmd, push); break;
        case FluidPass::Diffuse: recordDiffuse(cmd, c); break;
        case FluidPass::Project: recordProject(cmd, c, params_.max_pressure_cycles); break;
        case FluidPass::Volume: recordVolume(cmd, push, false); break;
        }
        recordGhosts(cmd, current_, push);
        recordHandOff(cmd);
    });
}

} // namespace bubble
