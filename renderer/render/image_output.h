#pragma once
// Writing frames: PNG (8 or 16 bit, sRGB-encoded) or EXR (half float, linear), chosen by the
// file extension, written to a temporary file and renamed so no half-written file is left.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace bubble {

struct ImageWriteOptions {
    int png_bits = 8; // 8 or 16
    // Text attributes: EXR header attributes, PNG text chunks.
    std::vector<std::pair<std::string, std::string>> metadata;
};

// `rgba` holds linear RGBA floats, row-major from the top-left.
// Throws std::runtime_error naming the file on failure.
void writeImage(const std::string& path, int width, int height, const std::vector<float>& rgba,
                const ImageWriteOptions& options = {});

// The same from linear RGB floats (opaque).
void writeRgbImage(const std::string& path, int width, int height, const std::vector<float>& rgb);

// Writes `channels` named float channels (e.g. "highlight.R") to an EXR as half floats (or
// 32-bit floats), with string metadata; same atomic write as writeImage.
void writeExrChannels(const std::string& path, int width, int height, const std::vector<std::string>& channels,
                      const std::vector<float>& pixels, const std::vector<std::pair<std::string, std::string>>& metadata,
                      bool full_float = false);

// A PNG of `channels` channels of 8 or 16 bits (`bits`), encoded in memory: `pixels` holds
// channel values already scaled to 0..2^bits - 1, row-major from the top-left, and goes in
// as it is (no transfer function). `name` only names the image in errors.
std::vector<unsigned char> encodePng(const std::string& name, int width, int height, int channels, int bits,
                                     const std::vector<uint16_t>& pixels);

// An image decoded from memory (any format OIIO reads): channel values in 0..1 for integer
// formats, as stored (no transfer function undone).
struct DecodedImage {
    int width = 0, height = 0, channels = 0, bits = 0;
    std::vector<float> pixels;
};
DecodedImage decodeImage(const std::string& name, const std::vector<unsigned char>& bytes);

// Sets NaN and Inf values to 0 and returns how many there were (a frame's writer warns).
size_t replaceNonFinite(std::vector<float>& values);

// The sRGB transfer function (IEC 61966-2-1) on one linear channel value.
float linearToSrgb(float linear);

} // namespace bubble
