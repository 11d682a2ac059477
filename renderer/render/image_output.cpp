#include "render/image_output.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace bubble {

float linearToSrgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

void writeWithOiio(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc pixel_type,
                   const void* pixels) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out) throw std::runtime_error(path + ": cannot create image writer: " + OIIO::geterror());
    if (!out->open(path, spec) || !out->write_image(pixel_type, pixels) || !out->close())
        throw std::runtime_error(path + ": cannot write image: " + out->geterror());
}

namespace fs = std::filesystem;

// Calls write(temp) with a temporary path beside `path` (same extension, so OIIO picks the
// same format), then renames it into place: readers never see a half-written file.
template <typename Write> void writeAtomically(const std::string& path, Write&& write) {
    const fs::path target(path);
    if (target.has_parent_path()) fs::create_directories(target.parent_path());
    const fs::path temp = target.parent_path() / ("." + target.stem().string() + ".tmp" +
                                                  std::to_string(getpid()) + target.extension().string());
    try {
        write(temp.string());
        fs::rename(temp, target);
    } catch (...) {
        std::error_code ec;
        fs::remove(temp, ec);
        throw;
    }
}

} // namespace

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
    writeAtomically(path, [&](const std::string& temp) {
        if (ext == ".exr") {
            OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::HALF);
            spec.attribute("compression", "zip");
            writeWithOiio(temp, spec, OIIO::TypeDesc::FLOAT, rgba.data());
            return;
        }
        const bool wide = options.png_bits == 16;
        const float scale = wide ? 65535.0f : 255.0f;
        std::vector<uint16_t> wide_pixels(wide ? rgba.size() : 0);
        std::vector<uint8_t> narrow_pixels(wide ? 0 : rgba.size());
        for (size_t i = 0; i < rgba.size(); ++i) {
            const float encoded = (i % 4 == 3) ? std::clamp(rgba[i], 0.0f, 1.0f) : linearToSrgb(rgba[i]);
            const auto value = std::lround(encoded * scale);
            if (wide) wide_pixels[i] = uint16_t(value);
            else narrow_pixels[i] = uint8_t(value);
        }
        OIIO::ImageSpec spec(width, height, 4, wide ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "sRGB");
        spec.attribute("oiio:UnassociatedAlpha", 1); // straight alpha, as PNG stores it
        writeWithOiio(temp, spec, spec.format,
                      wide ? static_cast<const void*>(wide_pixels.data()) : narrow_pixels.data());
    });
}

void writeExrChannels(const std::string& path, int width, int height, const std::vector<std::string>& channels,
                      const std::vector<float>& pixels, const std::vector<std::pair<std::string, std::string>>& metadata) {
    if (lowerExtension(path) != ".exr") throw std::runtime_error(path + ": expected an .exr file name");
    if (pixels.size() != size_t(width) * height * channels.size())
        throw std::runtime_error(path + ": pixel buffer does not match the channels");
    writeAtomically(path, [&](const std::string& temp) {
        OIIO::ImageSpec spec(width, height, int(channels.size()), OIIO::TypeDesc::HALF);
        spec.channelnames = channels;
        spec.attribute("compression", "zip");
        for (const auto& [key, value] : metadata) spec.attribute(key, value);
        writeWithOiio(temp, spec, OIIO::TypeDesc::FLOAT, pixels.data());
    });
}

} // namespace bubble
