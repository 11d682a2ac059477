#include "render/environment_map.h"

#include "base/input_file.h"
#include "scene/input_error.h"
#include "vk/context.h"
#include "vk/pipeline.h"

#include <Imath/half.h>
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace bubble {

namespace {
constexpr float kHalfMax = 65504.0f;
constexpr float kFilterMax = 1e30f;
} // namespace

glm::vec3 cubeFaceDirection(int face, float x, float y, uint32_t size) {
    const float a = 2.0f * (x + 0.5f) / float(size) - 1.0f, b = 2.0f * (y + 0.5f) / float(size) - 1.0f;
    switch (face) {
    case 0: return glm::normalize(glm::vec3(1, -b, -a));
    case 1: return glm::normalize(glm::vec3(-1, -b, a));
    case 2: return glm::normalize(glm::vec3(a, 1, b));
    case 3: return glm::normalize(glm::vec3(a, -1, -b));
    case 4: return glm::normalize(glm::vec3(a, -b, 1));
    default: return glm::normalize(glm::vec3(-a, -b, -1));
    }
}

EnvironmentMap::EnvironmentMap(vk::Context& context, const std::string& path, double max_memory_bytes, uint32_t face_size) {
    // Read under the one file rule, then decoded from memory: OpenImageIO opens nothing itself.
    const std::string bytes = readInputFile(path, "an environment image");
    OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open(path, nullptr, &memory);
    if (!in) throw InputError(path + ": cannot read the environment image: " + OIIO::geterror());
    const OIIO::ImageSpec spec = in->spec();
    if (spec.width < 4 || spec.height < 2 || std::abs(spec.width - 2 * spec.height) > 1)
        throw InputError(path + ": an equirectangular environment must be twice as wide as high, not " +
                         std::to_string(spec.width) + "x" + std::to_string(spec.height));
    // The header's size, before anything is allocated for it: RGB floats here and as many in
    // the decoder's buffers.
    const double bytes_needed = double(spec.width) * double(spec.height) * 3 * sizeof(float) * 2;
    if (bytes_needed > max_memory_bytes) {
        char text[200];
        std::snprintf(text, sizeof text, ": the environment image is %dx%d pixels: decoding it would need about %.1f GB, over the "
                      "limit of %g GB (--max-memory-gb)", spec.width, spec.height, bytes_needed / 1e9, max_memory_bytes / 1e9);
        throw InputError(path + text);
    }
    std::vector<float> pixels(size_t(spec.width) * spec.height * 3);
    if (!in->read_image(0, 0, 0, std::min(3, spec.nchannels), OIIO::TypeDesc::FLOAT, pixels.data(), 3 * sizeof(float)))
        throw InputError(path + ": cannot read the environment image: " + in->geterror());
    if (spec.nchannels < 3)
        for (size_t i = 0; i < size_t(spec.width) * spec.height; ++i) pixels[i * 3 + 1] = pixels[i * 3 + 2] = pixels[i * 3];
    // NaN, Inf or negative radiance would spread through the prefilter into every reflection.
    // Finite values stay (up to FLT_MAX), bounded far above the half floats' range so the
    // filtering's sums cannot overflow.
    size_t non_finite = 0, negative = 0;
    for (float& c : pixels)
        if (!std::isfinite(c)) c = 0.0f, ++non_finite;
        else if (c < 0) c = 0.0f, ++negative;
        else c = std::min(c, kFilterMax);
    if (non_finite || negative)
        std::fprintf(stderr, "bubble: warning: %s: %zu non-finite and %zu negative values in the environment set to 0\n",
                     path.c_str(), non_finite, negative);
    // The sun: the brightest of 64 x 32 blocks (their mean, so one hot pixel does not win).
    {
        const int bx = std::max(1, spec.width / 64), by = std::max(1, spec.height / 32);
        double best = 0;
        for (int y0 = 0; y0 + by <= spec.height; y0 += by)
            for (int x0 = 0; x0 + bx <= spec.width; x0 += bx) {
                glm::dvec3 sum(0.0);
                for (int y = y0; y < y0 + by; ++y)
                    for (int x = x0; x < x0 + bx; ++x) {
                        const float* p = &pixels[(size_t(y) * spec.width + x) * 3];
                        sum += glm::dvec3(p[0], p[1], p[2]);
                    }
                const double luminance = glm::dot(sum, glm::dvec3(0.2126, 0.7152, 0.0722));
                if (luminance <= best) continue;
                best = luminance;
                // The block's centre, the inverse of the look-up below.
                const double longitude = ((x0 + 0.5 * bx) / spec.width - 0.5) * 2 * M_PI, colatitude = (y0 + 0.5 * by) / spec.height * M_PI;
                const glm::vec3 direction(float(std::sin(colatitude) * std::cos(longitude)), float(std::cos(colatitude)),
                                          float(std::sin(colatitude) * std::sin(longitude)));
                brightest_ = Sun{direction, glm::vec3(sum / luminance)};
            }
    }
    const uint32_t size = face_size ? face_size : std::clamp(uint32_t(spec.width) / 4, 16u, 512u);
    auto texel = [&](int x, int y) {
        x = (x % spec.width + spec.width) % spec.width;
        y = std::clamp(y, 0, spec.height - 1);
        const float* p = &pixels[(size_t(y) * spec.width + x) * 3];
        return glm::vec3(p[0], p[1], p[2]);
    };
    std::vector<std::vector<float>> faces(6, std::vector<float>(size_t(size) * size * 4));
    for (int f = 0; f < 6; ++f)
        for (uint32_t y = 0; y < size; ++y)
            for (uint32_t x = 0; x < size; ++x) {
                const glm::vec3 d = cubeFaceDirection(f, float(x), float(y), size);
                // Longitude from +x towards +z, latitude from +y: the usual equirect layout.
                const float u = (std::atan2(d.z, d.x) / float(2 * M_PI) + 0.5f) * spec.width - 0.5f;
                const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / float(M_PI) * spec.height - 0.5f;
                const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
                const float tx = u - x0, ty = v - y0;
                const glm::vec3 c = glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), tx),
                                             glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), tx), ty);
                float* out = &faces[f][(size_t(y) * size + x) * 4];
                out[0] = c.r, out[1] = c.g, out[2] = c.b, out[3] = 1.0f;
            }
    upload(context, faces, size);
    loaded_ = true;
}

EnvironmentMap::EnvironmentMap(vk::Context& context) {
    upload(context, std::vector<std::vector<float>>(6, std::vector<float>{0, 0, 0, 1}), 1);
}

void EnvironmentMap::upload(vk::Context& context, const std::vector<std::vector<float>>& faces, uint32_t size) {
    uint32_t levels = 1;
    while ((size >> levels) > 0) ++levels;
    vk::ImageDesc desc{size, size, 6, levels};
    desc.format = VK_FORMAT_R16G16B16A16_SFLOAT;
    desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.view_type = VK_IMAGE_VIEW_TYPE_CUBE;
    desc.flags = VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT;
    cube_ = vk::Image(context, desc);
    // Mip chain: 2x2 box averages per face in float, so a sun brighter than a half float holds
    // its energy in the blurred levels, packed face after face per level as half floats; only
    // texels above the half maximum (65504) are clamped, and the shaders clamp below that.
    std::vector<std::vector<float>> level = faces;
    std::vector<std::vector<unsigned char>> bytes;
    for (uint32_t l = 0, s = size; l < levels; ++l, s = std::max(1u, s / 2)) {
        std::vector<unsigned char> packed(size_t(s) * s * 6 * 4 * sizeof(Imath::half));
        auto* h = reinterpret_cast<Imath::half*>(packed.data());
        for (int f = 0; f < 6; ++f)
            for (size_t i = 0; i < size_t(s) * s * 4; ++i) h[size_t(f) * s * s * 4 + i] = Imath::half(std::min(level[f][i], kHalfMax));
        bytes.push_back(std::move(packed));
        const uint32_t n = std::max(1u, s / 2);
        for (int f = 0; f < 6 && s > 1; ++f) {
            std::vector<float> next(size_t(n) * n * 4);
            for (uint32_t y = 0; y < n; ++y)
                for (uint32_t x = 0; x < n; ++x)
                    for (int c = 0; c < 4; ++c)
                        next[(size_t(y) * n + x) * 4 + c] =
                            0.25f * (level[f][((2 * y) * s + 2 * x) * 4 + c] + level[f][((2 * y) * s + 2 * x + 1) * 4 + c] +
                                     level[f][((2 * y + 1) * s + 2 * x) * 4 + c] + level[f][((2 * y + 1) * s + 2 * x + 1) * 4 + c]);
            level[f] = std::move(next);
        }
    }
    vk::uploadImageLevels(context, cube_, bytes);
    sampler_ = vk::makeSampler(context.device(), VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
}

} // namespace bubble
