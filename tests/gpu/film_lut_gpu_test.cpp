// The film tables uploaded as sampled images and sampled on the GPU agree with the CPU lookup
// (same texel convention, same mip chain) and so with the direct evaluation.
#include "support/gpu_fixture.h"

#include "common/foundation.h"
#include "render/film_textures.h"
#include "vk/buffer.h"
#include "vk/pipeline.h"

#include <cmath>
#include <cstdio>
#include <random>

namespace bubble {
namespace {

using testing::GpuTest;

TEST_F(GpuTest, FilmTablesSampledOnTheGpuMatchTheCpuLookup) {
    const Colorimetry colorimetry("D65");
    const FilmLuts luts = bakeFilmLuts(colorimetry);
    FilmTextures textures(context(), luts);
    const VkDevice device = context().device();

    struct Query { float thickness, cos_theta, lod, pad; };
    std::vector<Query> queries;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> thickness(0.0f, 3000.0f), cosine(0.0f, 1.0f);
    for (int lod : {0, 0, 0, 2, 5})
        for (int k = 0; k < 200; ++k) queries.push_back({thickness(rng), cosine(rng), float(lod), 0});
    queries.push_back({0.0f, 1.0f, 0, 0});    // both table corners
    queries.push_back({3000.0f, 0.0f, 0, 0});
    queries.push_back({4500.0f, 0.5f, 0, 0}); // past the end: clamps
    const uint32_t n = uint32_t(queries.size());

    auto query_buffer = vk::makeBuffer(context(), queries, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT);
    vk::Buffer results(context(), VkDeviceSize(n) * 2 * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::GpuOnly);
    const auto set_layout = vk::makeDescriptorSetLayout(
        device, {vk::binding(0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT),
                 vk::binding(1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_COMPUTE_BIT),
                 vk::binding(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT),
                 vk::binding(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_COMPUTE_BIT)});
    const auto layout = vk::makePipelineLayout(context(), {set_layout}, sizeof(gpu::SampleFilmLutPush),
                                               VK_SHADER_STAGE_COMPUTE_BIT);
    const auto shader = vk::loadShader(device, "test/sample_film_lut.comp");
    const auto pipeline = vk::makeComputePipeline(context(), layout, shader);
    vk::DescriptorAllocator descriptors(device, 1, {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 2},
                                                    {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2}});
    VkDescriptorSet set = descriptors.allocate(set_layout);
    const auto read_only = VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    vk::writeImageDescriptor(device, set, 0, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, textures.highlight().view(),
                             textures.sampler(), read_only);
    vk::writeImageDescriptor(device, set, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, textures.environment().view(),
                             textures.sampler(), read_only);
    vk::writeBufferDescriptor(device, set, 2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, query_buffer.descriptor());
    vk::writeBufferDescriptor(device, set, 3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, results.descriptor());
    gpu::SampleFilmLutPush push{textures.info(), n};
    context().submitOnce([&](VkCommandBuffer cmd) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
        vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, (n + 63) / 64, 1, 1);
    });
    const auto gpu_values = vk::downloadVector<float>(context(), results);

    // Half-float texels (~5e-4 relative) and the sampler's fixed-point filter weights.
    double worst = 0, sum = 0;
    size_t worst_query = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const Query& q = queries[i];
        for (int t = 0; t < 2; ++t) {
            const Rgb cpu = luts.lookup(t == 0 ? FilmTable::Highlight : FilmTable::Environment, q.thickness,
                                        q.cos_theta, int(q.lod));
            for (int c = 0; c < 3; ++c) {
                const double err = std::abs(gpu_values[(2 * i + t) * 4 + c] - cpu[c]);
                sum += err;
                if (err > worst) worst = err, worst_query = i;
            }
        }
    }
    std::printf("film tables GPU vs CPU: worst %.3g, mean %.3g over %u queries\n", worst, sum / (n * 6), n);
    EXPECT_LT(worst, 1.5e-3) << "worst at query " << worst_query << " (thickness " << queries[worst_query].thickness
                           << ", cos " << queries[worst_query].cos_theta << ", lod " << queries[worst_query].lod << ")";
    EXPECT_LT(sum / (n * 6), 1e-4);
    // The corner (0 nm, normal incidence) is black film; past the end it clamps to the last column.
    EXPECT_NEAR(gpu_values[(2 * (n - 3)) * 4 + 1], 0.0f, 1e-6);
    const Rgb edge = luts.lookup(FilmTable::Highlight, 3000.0, 0.5);
    EXPECT_NEAR(gpu_values[(2 * (n - 1)) * 4 + 0], edge[0], 2e-3);
}

} // namespace
} // namespace bubble
