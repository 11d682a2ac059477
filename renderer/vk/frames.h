#pragma once
// Per-frame submission: a ring of command buffers, each with a fence, and a retire queue so
// objects the GPU may still use are destroyed only after their frame's fence has signalled.
#include "vk/handle.h"

#include <functional>
#include <memory>
#include <vector>

namespace bubble::vk {

class Context;

class FrameRing {
public:
    explicit FrameRing(Context& context, uint32_t frames_in_flight = 2);
    ~FrameRing();
    FrameRing(const FrameRing&) = delete;
    FrameRing& operator=(const FrameRing&) = delete;

    // Waits for this slot's previous submission, destroys what was retired in it, and begins
    // recording its command buffer.
    VkCommandBuffer begin();
    // Ends recording and submits, waiting on `wait` (if any) and signalling `signal` (if any).
    void submit(VkSemaphore wait = VK_NULL_HANDLE,
                VkPipelineStageFlags2 wait_stage = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VkSemaphore signal = VK_NULL_HANDLE);

    // `destroy` runs once the GPU has finished the frame being recorded now.
    void retire(std::function<void()> destroy);
    template <typename T> void retireObject(T&& object) {
        auto holder = std::make_shared<T>(std::move(object));
        retire([holder]() mutable { holder.reset(); });
    }

    uint32_t slot() const { return slot_; }
    uint64_t frameNumber() const { return frame_number_; }
    uint32_t framesInFlight() const { return uint32_t(frames_.size()); }
    // Waits for every frame and runs all pending retirements.
    void waitAll();

private:
    struct Frame {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        Fence fence;
        std::vector<std::function<void()>> retired;
    };
    Context& context_;
    CommandPool pool_;
    std::vector<Frame> frames_;
    uint32_t slot_ = 0;
    uint64_t frame_number_ = 0;
    bool recording_ = false;
};

// Timestamp queries; values converted to milliseconds with the device's period.
class GpuTimer {
public:
    GpuTimer(Context& context, uint32_t query_count);
    void reset(VkCommandBuffer cmd);
    void write(VkCommandBuffer cmd, uint32_t query,
               VkPipelineStageFlags2 stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    // Waits for the results of queries [0, count).
    std::vector<uint64_t> read(uint32_t count);
    double milliseconds(uint64_t begin, uint64_t end) const;

private:
    Context& context_;
    QueryPool pool_;
    uint32_t count_;
    uint64_t valid_mask_;
};

} // namespace bubble::vk
