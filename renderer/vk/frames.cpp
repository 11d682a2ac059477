#include "vk/frames.h"

#include "vk/check.h"
#include "vk/context.h"

#include <stdexcept>

namespace bubble::vk {

FrameRing::FrameRing(Context& context, uint32_t frames_in_flight) : context_(context) {
    const VkDevice device = context.device();
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = context.queueFamily();
    VkCommandPool pool;
    VK_CHECK(vkCreateCommandPool(device, &pool_info, nullptr, &pool));
    pool_ = CommandPool(device, pool);

    frames_.resize(frames_in_flight);
    for (auto& frame : frames_) {
        VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
        alloc.commandPool = pool_;
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VK_CHECK(vkAllocateCommandBuffers(device, &alloc, &frame.cmd));
        VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
        fence_info.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VkFence fence;
        VK_CHECK(vkCreateFence(device, &fence_info, nullptr, &fence));
        frame.fence = Fence(device, fence);
    }
}

FrameRing::~FrameRing() {
    try {
        waitAll();
    } catch (...) {
        // Teardown after a device loss: nothing left to wait for.
    }
}

VkCommandBuffer FrameRing::begin() {
    if (recording_) throw std::logic_error("FrameRing::begin called twice without submit");
    Frame& frame = frames_[slot_];
    VkFence fence = frame.fence;
    VK_CHECK(vkWaitForFences(context_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
    for (auto& destroy : frame.retired) destroy();
    frame.retired.clear();
    VK_CHECK(vkResetCommandBuffer(frame.cmd, 0));
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(frame.cmd, &begin));
    recording_ = true;
    return frame.cmd;
}

void FrameRing::submit(VkSemaphore wait, VkPipelineStageFlags2 wait_stage, VkSemaphore signal) {
    if (!recording_) throw std::logic_error("FrameRing::submit without begin");
    Frame& frame = frames_[slot_];
    VK_CHECK(vkEndCommandBuffer(frame.cmd));
    VkFence fence = frame.fence;
    VK_CHECK(vkResetFences(context_.device(), 1, &fence));

    VkSemaphoreSubmitInfo wait_info{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    wait_info.semaphore = wait;
    wait_info.stageMask = wait_stage;
    VkSemaphoreSubmitInfo signal_info{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
    signal_info.semaphore = signal;
    signal_info.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = frame.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.waitSemaphoreInfoCount = wait ? 1 : 0;
    submit.pWaitSemaphoreInfos = &wait_info;
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    submit.signalSemaphoreInfoCount = signal ? 1 : 0;
    submit.pSignalSemaphoreInfos = &signal_info;
    VK_CHECK(vkQueueSubmit2(context_.queue(), 1, &submit, fence));
    recording_ = false;
    slot_ = (slot_ + 1) % uint32_t(frames_.size());
    ++frame_number_;
}

void FrameRing::retire(std::function<void()> destroy) {
    // While recording, the object belongs to the frame being recorded; between frames, to the
    // one submitted last (which is the most recent that could have used it).
    const uint32_t n = uint32_t(frames_.size());
    const uint32_t owner = recording_ ? slot_ : (slot_ + n - 1) % n;
    frames_[owner].retired.push_back(std::move(destroy));
}

void FrameRing::waitAll() {
    for (auto& frame : frames_) {
        VkFence fence = frame.fence;
        VK_CHECK(vkWaitForFences(context_.device(), 1, &fence, VK_TRUE, UINT64_MAX));
        for (auto& destroy : frame.retired) destroy();
        frame.retired.clear();
    }
}

GpuTimer::GpuTimer(Context& context, uint32_t query_count) : context_(context), count_(query_count) {
    VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    info.queryType = VK_QUERY_TYPE_TIMESTAMP;
    info.queryCount = query_count;
    VkQueryPool pool;
    VK_CHECK(vkCreateQueryPool(context.device(), &info, nullptr, &pool));
    pool_ = QueryPool(context.device(), pool);
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(context.physicalDevice(), &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(context.physicalDevice(), &count, families.data());
    const uint32_t bits = families[context.queueFamily()].timestampValidBits;
    valid_mask_ = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
}

void GpuTimer::reset(VkCommandBuffer cmd) { vkCmdResetQueryPool(cmd, pool_, 0, count_); }

void GpuTimer::write(VkCommandBuffer cmd, uint32_t query, VkPipelineStageFlags2 stage) {
    vkCmdWriteTimestamp2(cmd, stage, pool_, query);
}

std::vector<uint64_t> GpuTimer::read(uint32_t count) {
    std::vector<uint64_t> values(count);
    VK_CHECK(vkGetQueryPoolResults(context_.device(), pool_, 0, count, count * sizeof(uint64_t),
                                   values.data(), sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    for (auto& v : values) v &= valid_mask_;
    return values;
}

double GpuTimer::milliseconds(uint64_t begin, uint64_t end) const {
    return double((end - begin) & valid_mask_) * context_.timestampPeriodNs() * 1e-6;
}

} // namespace bubble::vk
