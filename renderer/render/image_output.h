#pragma once
// Writing frames: PNG (8 or 16 bit, sRGB-encoded) or EXR (half float, linear), chosen by the
// file extension, written to a temporary file and renamed so no half-written file is left.
#include <string>
#include <utility>
#include <vector>

namespace bubble {

struct ImageWriteOptions {
    int png_bits = 8; // 8 or 16
};

// `rgba` holds linear RGBA floats, row-major from the top-left.
// Throws std::runtime_error naming the file on failure.
void writeImage(const std::string& path, int width, int height, const std::vector<float>& rgba,
                const ImageWriteOptions& options = {});

// Writes `channels` named float channels (e.g. "highlight.R") to an EXR as half floats, with
// string metadata; same atomic write as writeImage.
void writeExrChannels(const std::string& path, int width, int height, const std::vector<std::string>& channels,
                      const std::vector<float>& pixels, const std::vector<std::pair<std::string, std::string>>& metadata);

// Sets NaN and Inf values to 0 and returns how many there were (a frame's writer warns).
size_t replaceNonFinite(std::vector<float>& values);

// The sRGB transfer function (IEC 61966-2-1) on one linear channel value.
float linearToSrgb(float linear);

} // namespace bubble
