#include "render/film_textures.h"

#include "vk/context.h"
#include "vk/pipeline.h"

#include <Imath/half.h>

#include <cstring>

namespace bubble {

namespace {

vk::Image uploadTable(vk::Context& context, const FilmLuts& luts, FilmTable table) {
    vk::ImageDesc desc{uint32_t(luts.levels[0].width), uint32_t(luts.levels[0].height)};
    desc.mip_levels = uint32_t(luts.levels.size());
    desc.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    vk::Image image(context, desc);
    std::vector<std::vector<unsigned char>> levels;
    for (const auto& level : luts.levels) {
        const auto& data = table == FilmTable::Highlight ? level.highlight : level.environment;
        std::vector<unsigned char> bytes(data.size() * sizeof(Imath::half));
        auto* h = reinterpret_cast<Imath::half*>(bytes.data());
        for (size_t i = 0; i < data.size(); ++i) h[i] = Imath::half(data[i]);
        levels.push_back(std::move(bytes));
    }
    vk::uploadImageLevels(context, image, levels);
    return image;
}

} // namespace

FilmTextures::FilmTextures(vk::Context& context, const FilmLuts& luts)
    : highlight_(uploadTable(context, luts, FilmTable::Highlight)),
      environment_(uploadTable(context, luts, FilmTable::Environment)),
      sampler_(vk::makeSampler(context.device(), VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE)),
      info_(float(luts.params.thickness_samples), float(luts.params.angle_samples),
            float(luts.params.max_thickness_nm), 0.0f) {}

} // namespace bubble
