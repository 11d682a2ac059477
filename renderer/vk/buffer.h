#pragma once
// Buffers with their own memory, and staging upload / readback through one-shot submits.
#include "vk/handle.h"

#include <cstddef>
#include <vector>

namespace bubble::vk {

class Context;

enum class MemoryUse {
    GpuOnly,  // device-local; filled by upload() or by shaders
    Upload,   // host-visible, coherent, persistently mapped (staging, per-frame uniforms)
    Readback, // host-visible, coherent, cached when the device offers it
};

class Buffer {
public:
    Buffer() = default;
    Buffer(Context& context, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use);

    VkBuffer get() const { return buffer_; }
    operator VkBuffer() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    // Non-null for Upload and Readback buffers.
    void* mapped() const { return mapped_; }
    VkDescriptorBufferInfo descriptor() const { return {buffer_, 0, size_}; }

private:
    RawBuffer buffer_;
    Memory memory_;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
};

// Device memory of a type with `required` properties (and `preferred` ones where possible).
Memory allocateMemory(Context& context, const VkMemoryRequirements& requirements, VkMemoryPropertyFlags required,
                      VkMemoryPropertyFlags preferred);

// A global memory dependency: writes of `src` stages made visible to `dst` stages.
void memoryBarrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);
// A barrier on the whole of `buffer`, for bufferBarriers.
VkBufferMemoryBarrier2 bufferBarrier(VkBuffer buffer, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                                     VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);
void bufferBarriers(VkCommandBuffer cmd, const VkBufferMemoryBarrier2* barriers, uint32_t count);

// Copies host data into `dst` (any memory use) through a staging buffer.
void upload(Context& context, const Buffer& dst, const void* data, VkDeviceSize size,
            VkDeviceSize offset = 0);
// Copies `size` bytes of `src` back to the host.
void download(Context& context, const Buffer& src, void* data, VkDeviceSize size,
              VkDeviceSize offset = 0);

template <typename T>
Buffer makeBuffer(Context& context, const std::vector<T>& data, VkBufferUsageFlags usage) {
    Buffer buffer(context, data.size() * sizeof(T), usage,
                  MemoryUse::GpuOnly);
    upload(context, buffer, data.data(), data.size() * sizeof(T));
    return buffer;
}

template <typename T> std::vector<T> downloadVector(Context& context, const Buffer& src) {
    std::vector<T> out(src.size() / sizeof(T));
    download(context, src, out.data(), out.size() * sizeof(T));
    return out;
}

} // namespace bubble::vk
