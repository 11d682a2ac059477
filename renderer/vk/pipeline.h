#pragma once
// Shader modules from the SPIR-V compiled at build time (built into the library), descriptor set layouts and sets,
// pipeline layouts (push constants within the device limit), compute and graphics pipelines.
#include "vk/handle.h"

#include <initializer_list>
#include <string>
#include <vector>

namespace bubble::vk {

class Context;

// `name` is the source path under shaders/ without ".glsl", e.g. "test/fill.comp".
ShaderModule loadShader(VkDevice device, const std::string& name);

DescriptorSetLayout makeDescriptorSetLayout(VkDevice device,
                                            std::initializer_list<VkDescriptorSetLayoutBinding> bindings);
VkDescriptorSetLayoutBinding binding(uint32_t index, VkDescriptorType type, VkShaderStageFlags stages,
                                     uint32_t count = 1);

// Throws when push_constant_bytes exceeds the device's maxPushConstantsSize.
PipelineLayout makePipelineLayout(const Context& context, std::initializer_list<VkDescriptorSetLayout> sets,
                                  uint32_t push_constant_bytes, VkShaderStageFlags push_stages);

struct SpecializationConstants {
    std::vector<VkSpecializationMapEntry> entries;
    std::vector<uint32_t> data;
    SpecializationConstants& add(uint32_t id, uint32_t value);
    SpecializationConstants& add(uint32_t id, float value);
};

// Both make their pipeline through the context's pipeline cache, with its statistics flags.
Pipeline makeComputePipeline(const Context& context, VkPipelineLayout layout, const ShaderModule& shader,
                             const SpecializationConstants* spec = nullptr);

struct GraphicsPipelineDesc {
    VkPipelineLayout layout = VK_NULL_HANDLE;
    VkShaderModule vertex = VK_NULL_HANDLE;
    VkShaderModule fragment = VK_NULL_HANDLE;
    std::vector<VkVertexInputBindingDescription> vertex_bindings;
    std::vector<VkVertexInputAttributeDescription> vertex_attributes;
    VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkCullModeFlags cull = VK_CULL_MODE_NONE;
    VkFrontFace front_face = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    VkFormat color_format = VK_FORMAT_R16G16B16A16_SFLOAT;
    VkFormat depth_format = VK_FORMAT_UNDEFINED; // no depth attachment
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT; // of the attachments
    bool depth_test = false;
    bool depth_write = false;
    bool dynamic_depth_test = false; // depth_test set while recording (vkCmdSetDepthTestEnable)
    VkPipelineColorBlendAttachmentState blend = opaque();
    const SpecializationConstants* fragment_spec = nullptr;

    static VkPipelineColorBlendAttachmentState opaque();
};

Pipeline makeGraphicsPipeline(const Context& context, const GraphicsPipelineDesc& desc);

// A pipeline by the name `bubble info --pipelines` gives it ("flow.advect", "render.sky").
struct NamedPipeline {
    std::string name;
    VkPipeline pipeline;
};

DescriptorPool makeDescriptorPool(VkDevice device, uint32_t max_sets, std::initializer_list<VkDescriptorPoolSize> sizes,
                                  VkDescriptorPoolCreateFlags flags = 0);
VkDescriptorSet allocateDescriptorSet(VkDevice device, VkDescriptorPool pool, VkDescriptorSetLayout layout);

// A pool sized for `max_sets` sets of the given mix of descriptors; sets live as long as it.
class DescriptorAllocator {
public:
    DescriptorAllocator(VkDevice device, uint32_t max_sets, std::initializer_list<VkDescriptorPoolSize> sizes);
    VkDescriptorSet allocate(VkDescriptorSetLayout layout);

private:
    VkDevice device_;
    DescriptorPool pool_;
};

void writeBufferDescriptor(VkDevice device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                           VkDescriptorBufferInfo info);
// A texel buffer descriptor (uniform or storage texel buffer) for `view`.
void writeTexelBufferDescriptor(VkDevice device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                                VkBufferView view);
// A view of the whole of `buffer` as texels of `format`.
BufferView makeBufferView(VkDevice device, VkBuffer buffer, VkFormat format, VkDeviceSize range = VK_WHOLE_SIZE);
void writeImageDescriptor(VkDevice device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                          VkImageView view, VkSampler sampler, VkImageLayout layout);

Sampler makeSampler(VkDevice device, VkFilter filter, VkSamplerAddressMode address,
                    float max_lod = VK_LOD_CLAMP_NONE);

} // namespace bubble::vk
