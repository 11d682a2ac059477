#include "burst/gpu_burst.h"

#include "vk/context.h"
#include "fluid/gpu_fluid_resources.h" // groupsFor, interiorGroups

#include <stdexcept>

namespace bubble {

namespace {

constexpr VkBufferUsageFlags kUsage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr uint32_t kSetsPerPool = 32;
constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
constexpr VkAccessFlags2 kComputeAccess = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;

void computeBarrier(VkCommandBuffer cmd) { vk::memoryBarrier(cmd, kCompute, kComputeAccess, kCompute, kComputeAccess); }

} // namespace

constexpr const char* kBurstShaders[BurstPipelines::kKernels] = {"burst/burst_seed.comp", "burst/burst_relax.comp",
                                                                  "burst/burst_ghosts.comp", "burst/burst_give.comp",
                                                                  "burst/burst_take.comp", "burst/burst_draw.comp"};

BurstPipelines::BurstPipelines(vk::Context& context) {
    const VkDevice device = context.device();
    const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (uint32_t b = 0; b < BUBBLE_BURST_BINDINGS; ++b) bindings.push_back(vk::binding(b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs));
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = uint32_t(bindings.size());
    info.pBindings = bindings.data();
    VkDescriptorSetLayout raw;
    if (vkCreateDescriptorSetLayout(device, &info, nullptr, &raw) != VK_SUCCESS) throw std::runtime_error("burst: descriptor set layout");
    set_layout = vk::DescriptorSetLayout(device, raw);
    layout = vk::makePipelineLayout(context, {set_layout}, sizeof(gpu::BurstPush), cs);
    for (int k = 0; k < kKernels; ++k) kernels[k] = vk::makeComputePipeline(context, layout, vk::loadShader(device, kBurstShaders[k]));
}

std::vector<vk::NamedPipeline> BurstPipelines::named() const {
    std::vector<vk::NamedPipeline> named;
    for (int k = 0; k < kKernels; ++k) {
        const std::string shader = kBurstShaders[k];
        named.push_back({"burst." + shader.substr(shader.find("/burst_") + 7, shader.rfind(".comp") - shader.find("/burst_") - 7), kernels[k]});
    }
    return named;
}

GpuBurstEngine::GpuBurstEngine(vk::Context& context, const FluidGrid& grid) : context_(context), grid_(grid), pipelines_(context) {
    for (auto& r : records_) r = vk::Buffer(context, grid.cellCount() * sizeof(glm::vec4), kUsage, vk::MemoryUse::GpuOnly);
    counts_ = vk::Buffer(context, sizeof(gpu::BurstCounts), kUsage, vk::MemoryUse::Readback);
    cell_pos_ = vk::makeBuffer(context, burstCellPositions(grid), kUsage);
    cell_normal_ = vk::makeBuffer(context, burstCellNormals(grid), kUsage);
    edges_ = vk::makeBuffer(context, grid.edges, kUsage);
    const std::vector<gpu::GhostEntry> ghosts(grid.ghosts.begin(), grid.ghosts.begin() + long(grid.ghostCount()));
    ghosts_ = vk::makeBuffer(context, ghosts, kUsage);
    sources_ = vk::makeBuffer(context, grid.sources, kUsage);
    reset();
}

GpuBurstEngine::~GpuBurstEngine() = default;

void GpuBurstEngine::reset() {
    const std::vector<glm::vec4> fresh(grid_.cellCount(), glm::vec4(gpu::kBurstNever, 0.0f, 0.0f, 0.0f));
    vk::upload(context_, records_[0], fresh.data(), fresh.size() * sizeof(glm::vec4));
    current_ = 0;
    *static_cast<gpu::BurstCounts*>(counts_.mapped()) = {};
}

VkDescriptorSet GpuBurstEngine::set(int in, int out, const vk::Buffer* draw) {
    if (!film_) throw std::logic_error("GpuBurstEngine: no film buffer set");
    const vk::Buffer& drawn = draw ? *draw : records_[out]; // bound but not written by other passes
    const auto key = std::make_tuple(film_->get(), drawn.get(), in, out);
    if (auto it = sets_.find(key); it != sets_.end()) return it->second;
    const VkDevice device = context_.device();
    if (pools_.empty() || sets_in_last_pool_ == kSetsPerPool) {
        pools_.push_back(std::make_unique<vk::DescriptorAllocator>(
            device, kSetsPerPool, std::initializer_list<VkDescriptorPoolSize>{{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, BUBBLE_BURST_BINDINGS * kSetsPerPool}}));
        sets_in_last_pool_ = 0;
    }
    const VkDescriptorSet s = pools_.back()->allocate(pipelines_.set_layout);
    ++sets_in_last_pool_;
    const vk::Buffer* buffers[BUBBLE_BURST_BINDINGS] = {&records_[in], &records_[out], film_, &counts_, &cell_pos_,
                                                        &edges_, &ghosts_, &sources_, &drawn, &cell_normal_};
    for (uint32_t b = 0; b < BUBBLE_BURST_BINDINGS; ++b)
        vk::writeBufferDescriptor(device, s, b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, buffers[b]->descriptor());
    sets_[key] = s;
    return s;
}

// Interior passes read the current record and write the other, which becomes current; the
// ghost pass fills the current one in place; the draw pass writes `draw`.
void GpuBurstEngine::dispatch(VkCommandBuffer cmd, Kernel kernel, const gpu::BurstPush& push_in, const vk::Buffer* draw) {
    gpu::BurstPush push = push_in;
    push.n = grid_.n;
    push.patches = grid_.patches;
    const bool in_place = kernel == Ghosts || kernel == Draw;
    const int in = current_, out = in_place ? current_ : 1 - current_;
    glm::uvec3 groups = interiorGroups(grid_);
    if (kernel == Ghosts) push.mode = uint32_t(grid_.ghostCount()), groups = {groupsFor(grid_.ghostCount()), 1, 1};
    if (kernel == Draw) push.mode = uint32_t(grid_.cellCount()), groups = {groupsFor(grid_.cellCount()), 1, 1};
    const VkDescriptorSet s = set(in, out, draw);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_.kernels[kernel]);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines_.layout, 0, 1, &s, 0, nullptr);
    vkCmdPushConstants(cmd, pipelines_.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
    vkCmdDispatch(cmd, groups.x, groups.y, groups.z);
    computeBarrier(cmd);
    current_ = out;
}

void GpuBurstEngine::recordSeed(VkCommandBuffer cmd, const gpu::BurstPush& push) {
    computeBarrier(cmd); // after the flow's step
    dispatch(cmd, Seed, push);
    dispatch(cmd, Ghosts, push);
}

void GpuBurstEngine::recordSubStep(VkCommandBuffer cmd, const gpu::BurstPush& push) {
    computeBarrier(cmd);
    for (int r = 0; r < BUBBLE_BURST_RELAX_PASSES; ++r) {
        dispatch(cmd, Relax, push);
        dispatch(cmd, Ghosts, push);
    }
    for (Kernel k : {Give, Take}) {
        dispatch(cmd, k, push);
        dispatch(cmd, Ghosts, push);
    }
}

void GpuBurstEngine::recordDraw(VkCommandBuffer cmd, const gpu::BurstPush& push, const vk::Buffer& dst) {
    if (dst.size() < drawBytes(grid_)) throw std::logic_error("GpuBurstEngine: the drawing buffer is too small");
    computeBarrier(cmd);
    dispatch(cmd, Draw, push, &dst);
    vk::memoryBarrier(cmd, kCompute, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                      VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                      VK_ACCESS_2_SHADER_READ_BIT); // storage (droplets) and texels (the film)
}

uint32_t GpuBurstEngine::seed(const gpu::BurstPush& push) {
    const uint32_t before = seeded();
    context_.submitOnce([&](VkCommandBuffer cmd) { recordSeed(cmd, push); });
    return seeded() - before;
}

void GpuBurstEngine::subStep(const gpu::BurstPush& push) {
    context_.submitOnce([&](VkCommandBuffer cmd) { recordSubStep(cmd, push); });
}

uint32_t GpuBurstEngine::seeded() const { return static_cast<const volatile gpu::BurstCounts*>(counts_.mapped())->seeded; }
uint32_t GpuBurstEngine::swept() { return static_cast<const volatile gpu::BurstCounts*>(counts_.mapped())->swept; }

std::vector<glm::vec4> GpuBurstEngine::record() { return vk::downloadVector<glm::vec4>(context_, records_[current_]); }

void GpuBurstEngine::geometryChanged() {
    const std::vector<glm::vec4> positions = burstCellPositions(grid_), normals = burstCellNormals(grid_);
    vk::upload(context_, cell_pos_, positions.data(), positions.size() * sizeof(glm::vec4));
    vk::upload(context_, cell_normal_, normals.data(), normals.size() * sizeof(glm::vec4));
}

} // namespace bubble
