#include "vk/pipeline.h"

#include "vk/check.h"
#include "vk/context.h"
#include "vk/embedded_shaders.h"

#include <cstring>
#include <stdexcept>

namespace bubble::vk {

ShaderModule loadShader(VkDevice device, const std::string& name) {
    const EmbeddedShader* shader = nullptr;
    for (size_t k = 0; k < kEmbeddedShaderCount && !shader; ++k)
        if (name == kEmbeddedShaders[k].name) shader = &kEmbeddedShaders[k];
    if (!shader) throw std::runtime_error("no compiled shader " + name + " in this build");
    const size_t size = size_t(shader->end - shader->begin);
    if (size == 0 || size % 4 != 0) throw std::runtime_error("corrupt SPIR-V of shader " + name);
    VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    info.codeSize = size;
    info.pCode = reinterpret_cast<const uint32_t*>(shader->begin); // aligned to 4 by the assembler
    VkShaderModule module;
    VK_CHECK(vkCreateShaderModule(device, &info, nullptr, &module));
    return ShaderModule(device, module);
}

VkDescriptorSetLayoutBinding binding(uint32_t index, VkDescriptorType type, VkShaderStageFlags stages,
                                     uint32_t count) {
    return {index, type, count, stages, nullptr};
}

DescriptorSetLayout makeDescriptorSetLayout(VkDevice device,
                                            std::initializer_list<VkDescriptorSetLayoutBinding> bindings) {
    VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    info.bindingCount = uint32_t(bindings.size());
    info.pBindings = bindings.begin();
    VkDescriptorSetLayout layout;
    VK_CHECK(vkCreateDescriptorSetLayout(device, &info, nullptr, &layout));
    return DescriptorSetLayout(device, layout);
}

PipelineLayout makePipelineLayout(const Context& context, std::initializer_list<VkDescriptorSetLayout> sets,
                                  uint32_t push_constant_bytes, VkShaderStageFlags push_stages) {
    const uint32_t limit = context.properties().limits.maxPushConstantsSize;
    if (push_constant_bytes > limit)
        throw std::runtime_error("push constants of " + std::to_string(push_constant_bytes) +
                                 " bytes exceed the device limit of " + std::to_string(limit));
    VkPushConstantRange range{push_stages, 0, push_constant_bytes};
    VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    info.setLayoutCount = uint32_t(sets.size());
    info.pSetLayouts = sets.begin();
    info.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
    info.pPushConstantRanges = &range;
    VkPipelineLayout layout;
    VK_CHECK(vkCreatePipelineLayout(context.device(), &info, nullptr, &layout));
    return PipelineLayout(context.device(), layout);
}

SpecializationConstants& SpecializationConstants::add(uint32_t id, uint32_t value) {
    entries.push_back({id, uint32_t(data.size() * 4), 4});
    data.push_back(value);
    return *this;
}

SpecializationConstants& SpecializationConstants::add(uint32_t id, float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, 4);
    return add(id, bits);
}

namespace {
VkSpecializationInfo specializationInfo(const SpecializationConstants* spec) {
    VkSpecializationInfo info{};
    if (spec) {
        info.mapEntryCount = uint32_t(spec->entries.size());
        info.pMapEntries = spec->entries.data();
        info.dataSize = spec->data.size() * 4;
        info.pData = spec->data.data();
    }
    return info;
}
} // namespace

Pipeline makeComputePipeline(const Context& context, VkPipelineLayout layout, const ShaderModule& shader,
                             const SpecializationConstants* spec) {
    const VkDevice device = context.device();
    const VkSpecializationInfo spec_info = specializationInfo(spec);
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    info.stage.module = shader;
    info.stage.pName = "main";
    info.stage.pSpecializationInfo = spec ? &spec_info : nullptr;
    info.layout = layout;
    info.flags = context.pipelineCreateFlags();
    VkPipeline pipeline;
    VK_CHECK(vkCreateComputePipelines(device, context.pipelineCache(), 1, &info, nullptr, &pipeline));
    return Pipeline(device, pipeline);
}

VkPipelineColorBlendAttachmentState GraphicsPipelineDesc::opaque() {
    VkPipelineColorBlendAttachmentState state{};
    state.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                           VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    return state;
}

Pipeline makeGraphicsPipeline(const Context& context, const GraphicsPipelineDesc& desc) {
    const VkDevice device = context.device();
    const VkSpecializationInfo frag_spec = specializationInfo(desc.fragment_spec);
    VkPipelineShaderStageCreateInfo stages[2]{};
    stages[0] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = desc.vertex;
    stages[0].pName = "main";
    stages[1] = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = desc.fragment;
    stages[1].pName = "main";
    stages[1].pSpecializationInfo = desc.fragment_spec ? &frag_spec : nullptr;

    VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    vertex_input.vertexBindingDescriptionCount = uint32_t(desc.vertex_bindings.size());
    vertex_input.pVertexBindingDescriptions = desc.vertex_bindings.data();
    vertex_input.vertexAttributeDescriptionCount = uint32_t(desc.vertex_attributes.size());
    vertex_input.pVertexAttributeDescriptions = desc.vertex_attributes.data();

    VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    assembly.topology = desc.topology;
    VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = desc.cull;
    raster.frontFace = desc.front_face;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    multisample.rasterizationSamples = desc.samples;
    VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    depth.depthTestEnable = desc.depth_test;
    depth.depthWriteEnable = desc.depth_write;
    depth.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    blend.attachmentCount = 1;
    blend.pAttachments = &desc.blend;
    const VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR, VK_DYNAMIC_STATE_DEPTH_TEST_ENABLE};
    VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
    dynamic.dynamicStateCount = desc.dynamic_depth_test ? 3 : 2;
    dynamic.pDynamicStates = dynamic_states;

    VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    rendering.colorAttachmentCount = 1;
    rendering.pColorAttachmentFormats = &desc.color_format;
    rendering.depthAttachmentFormat = desc.depth_format;

    VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = desc.layout;
    info.flags = context.pipelineCreateFlags();
    VkPipeline pipeline;
    VK_CHECK(vkCreateGraphicsPipelines(device, context.pipelineCache(), 1, &info, nullptr, &pipeline));
    return Pipeline(device, pipeline);
}

DescriptorPool makeDescriptorPool(VkDevice device, uint32_t max_sets, std::initializer_list<VkDescriptorPoolSize> sizes,
                                  VkDescriptorPoolCreateFlags flags) {
    VkDescriptorPoolCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    info.flags = flags;
    info.maxSets = max_sets;
    info.poolSizeCount = uint32_t(sizes.size());
    info.pPoolSizes = sizes.begin();
    VkDescriptorPool pool;
    VK_CHECK(vkCreateDescriptorPool(device, &info, nullptr, &pool));
    return DescriptorPool(device, pool);
}

DescriptorAllocator::DescriptorAllocator(VkDevice device, uint32_t max_sets,
                                         std::initializer_list<VkDescriptorPoolSize> sizes)
    : device_(device), pool_(makeDescriptorPool(device, max_sets, sizes)) {}

VkDescriptorSet allocateDescriptorSet(VkDevice device, VkDescriptorPool pool, VkDescriptorSetLayout layout) {
    VkDescriptorSetAllocateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    info.descriptorPool = pool;
    info.descriptorSetCount = 1;
    info.pSetLayouts = &layout;
    VkDescriptorSet set;
    VK_CHECK(vkAllocateDescriptorSets(device, &info, &set));
    return set;
}

VkDescriptorSet DescriptorAllocator::allocate(VkDescriptorSetLayout layout) {
    return allocateDescriptorSet(device_, pool_, layout);
}

namespace {
// One descriptor of `set`; the caller fills in what it points at.
VkWriteDescriptorSet descriptorWrite(VkDescriptorSet set, uint32_t binding, VkDescriptorType type) {
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set;
    write.dstBinding = binding;
    write.descriptorCount = 1;
    write.descriptorType = type;
    return write;
}
} // namespace

void writeBufferDescriptor(VkDevice device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                           VkDescriptorBufferInfo info) {
    VkWriteDescriptorSet write = descriptorWrite(set, binding, type);
    write.pBufferInfo = &info;
    vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
}

void writeTexelBufferDescriptor(VkDevice device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                                VkBufferView view) {
    VkWriteDescriptorSet write = descriptorWrite(set, binding, type);
    write.pTexelBufferView = &view;
    vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
}

BufferView makeBufferView(VkDevice device, VkBuffer buffer, VkFormat format, VkDeviceSize range) {
    VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    info.buffer = buffer;
    info.format = format;
    info.offset = 0;
    info.range = range;
    VkBufferView view;
    VK_CHECK(vkCreateBufferView(device, &info, nullptr, &view));
    return BufferView(device, view);
}

void writeImageDescriptor(VkDevice device, VkDescriptorSet set, uint32_t binding, VkDescriptorType type,
                          VkImageView view, VkSampler sampler, VkImageLayout layout) {
    VkDescriptorImageInfo info{sampler, view, layout};
    VkWriteDescriptorSet write = descriptorWrite(set, binding, type);
    write.pImageInfo = &info;
    vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
}

Sampler makeSampler(VkDevice device, VkFilter filter, VkSamplerAddressMode address, float max_lod) {
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = filter;
    info.minFilter = filter;
    info.mipmapMode = filter == VK_FILTER_LINEAR ? VK_SAMPLER_MIPMAP_MODE_LINEAR : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    info.addressModeU = info.addressModeV = info.addressModeW = address;
    info.maxLod = max_lod;
    VkSampler sampler;
    VK_CHECK(vkCreateSampler(device, &info, nullptr, &sampler));
    return Sampler(device, sampler);
}

} // namespace bubble::vk
