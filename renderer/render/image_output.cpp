#include "render/image_output.h"

#include "base/atomic_file.h"
#include "base/file_names.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>

namespace bubble {

size_t replaceNonFinite(std::vector<float>& values) {
    size_t count = 0;
    for (float& v : values)
        if (!std::isfinite(v)) v = 0.0f, ++count;
    return count;
}

float linearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {

// Encodes the image in memory, in the format of `path`'s extension.
std::vector<unsigned char> encodeWithOiio(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc pixel_type,
                                          const void* pixels) {
    std::vector<unsigned char> encoded;
    OIIO::Filesystem::IOVecOutput memory(encoded);
    auto out = OIIO::ImageOutput::create(path, &memory);
    if (!out) throw std::runtime_error(path + ": cannot create image writer: " + OIIO::geterror());
    if (!out->supports("ioproxy")) throw std::logic_error(path + ": the image writer cannot encode into memory");
    if (!out->open(path, spec) || !out->write_image(pixel_type, pixels) || !out->close())
        throw std::runtime_error(path + ": cannot encode the image: " + out->geterror());
    return encoded;
}

// Encodes in memory, then writes with writeFileAtomically: OIIO's PNG writer does not report
// a failed write itself.
void writeWithOiio(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc pixel_type,
                   const void* pixels) {
    const auto encoded = encodeWithOiio(path, spec, pixel_type, pixels);
    writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

} // namespace

std::vector<unsigned char> encodePng(const std::string& name, int width, int height, int channels, int bits,
                                     const std::vector<uint16_t>& pixels) {
    if (pixels.size() != size_t(width) * height * channels) throw std::logic_error(name + ": pixel buffer does not match the image");
    OIIO::ImageSpec spec(width, height, channels, bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
    if (bits == 16) return encodeWithOiio(name + ".png", spec, OIIO::TypeDesc::UINT16, pixels.data());
    const std::vector<uint8_t> narrow(pixels.begin(), pixels.end());
    return encodeWithOiio(name + ".png", spec, OIIO::TypeDesc::UINT8, narrow.data());
}

DecodedImage decodeImage(const std::string& name, const std::vector<unsigned char>& bytes) {
    OIIO::Filesystem::IOMemReader memory(bytes.data(), bytes.size());
    auto in = OIIO::ImageInput::open(name, nullptr, &memory);
    if (!in) throw std::runtime_error(name + ": cannot decode the image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    DecodedImage image{spec.width, spec.height, spec.nchannels, int(spec.format.size() * 8), {}};
    image.pixels.resize(size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data()))
        throw std::runtime_error(name + ": cannot decode the image: " + in->geterror());
    return image;
}

// Linear Rec. 709 / sRGB primaries and D65 white (alpha premultiplied: EXR's own rule).
static void setRec709Chromaticities(OIIO::ImageSpec& spec) {
    const float chromaticities[8] = {0.64f, 0.33f, 0.30f, 0.60f, 0.15f, 0.06f, 0.3127f, 0.3290f};
    spec.attribute("chromaticities", OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, 8), chromaticities);
}

constexpr size_t kSrgbTableSize = 16384;
constexpr int kPngFilterSub = 0x10; // libpng's PNG_FILTER_SUB, as OIIO's "png:filter" takes it

void writeImage(const std::string& path, int width, int height, const std::vector<float>& rgba,
                const ImageWriteOptions& options) {
    if (rgba.size() != size_t(width) * height * 4)
        throw std::runtime_error(path + ": pixel buffer does not match " + std::to_string(width) + "x" +
                                 std::to_string(height));
    const std::string ext = lowerExtension(path);
    if (ext != ".exr" && ext != ".png")
        throw std::runtime_error(path + ": unsupported image type '" + ext + "' (use .png or .exr)");
    if (ext == ".png" && options.png_bits != 8 && options.png_bits != 16)
        throw std::runtime_error(path + ": PNG bit depth must be 8 or 16");
    {
        if (ext == ".exr") {
            OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::HALF);
            spec.attribute("compression", "zip");
            setRec709Chromaticities(spec);
            for (const auto& [key, value] : options.metadata) spec.attribute(key, value);
            writeWithOiio(path, spec, OIIO::TypeDesc::FLOAT, rgba.data());
            return;
        }
        const bool wide = options.png_bits == 16;
        const float scale = wide ? 65535.0f : 255.0f;
        std::vector<uint16_t> wide_pixels(wide ? rgba.size() : 0);
        std::vector<uint8_t> narrow_pixels(wide ? 0 : rgba.size());
        // 8-bit values from a table of the curve (within a fifth of a step of the exact one);
        // 16-bit ones exactly.
        static const std::vector<uint8_t> srgb8 = [] {
            std::vector<uint8_t> table(kSrgbTableSize + 1);
            for (size_t k = 0; k <= kSrgbTableSize; ++k) table[k] = uint8_t(std::lround(255.0f * linearToSrgb(float(k) / kSrgbTableSize)));
            return table;
        }();
        for (size_t i = 0; i < rgba.size(); ++i) {
            const float c = std::clamp(rgba[i], 0.0f, 1.0f);
            if (wide) wide_pixels[i] = uint16_t(std::lround(scale * ((i % 4 == 3) ? c : linearToSrgb(c))));
            else narrow_pixels[i] = (i % 4 == 3) ? uint8_t(std::lround(255.0f * c)) : srgb8[size_t(c * kSrgbTableSize + 0.5f)];
        }
        OIIO::ImageSpec spec(width, height, 4, wide ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("oiio:UnassociatedAlpha", 1); // straight alpha, as PNG stores it
        // For speed (a frame is written while the next is drawn): the fastest compression level,
        // and every row filtered by its left neighbour instead of libpng trying all five filters
        // on each: much less CPU a frame for a few percent more bytes.
        spec.attribute("png:compressionLevel", 1);
        spec.attribute("png:filter", kPngFilterSub);
        for (const auto& [key, value] : options.metadata) spec.attribute(key, value);
        writeWithOiio(path, spec, spec.format,
                      wide ? static_cast<const void*>(wide_pixels.data()) : narrow_pixels.data());
    }
}

void writeRgbImage(const std::string& path, int width, int height, const std::vector<float>& rgb) {
    std::vector<float> rgba(size_t(width) * height * 4);
    for (size_t i = 0; i < size_t(width) * height; ++i) {
        for (int c = 0; c < 3; ++c) rgba[i * 4 + c] = rgb[i * 3 + c];
        rgba[i * 4 + 3] = 1.0f;
    }
    writeImage(path, width, height, rgba);
}

void writeExrChannels(const std::string& path, int width, int height, const std::vector<std::string>& channels,
                      const std::vector<float>& pixels, const std::vector<std::pair<std::string, std::string>>& metadata,
                      bool full_float) {
    if (lowerExtension(path) != ".exr") throw std::runtime_error(path + ": expected an .exr file name");
    if (pixels.size() != size_t(width) * height * channels.size())
        throw std::runtime_error(path + ": pixel buffer does not match the channels");
    OIIO::ImageSpec spec(width, height, int(channels.size()), full_float ? OIIO::TypeDesc::FLOAT : OIIO::TypeDesc::HALF);
    spec.channelnames = channels;
    spec.attribute("compression", "zip");
    setRec709Chromaticities(spec);
    for (const auto& [key, value] : metadata) spec.attribute(key, value);
    writeWithOiio(path, spec, OIIO::TypeDesc::FLOAT, pixels.data());
}

} // namespace bubble
