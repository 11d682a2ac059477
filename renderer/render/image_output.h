#pragma once
// Writing frames: PNG (8 or 16 bit, sRGB-encoded) or EXR (half float, linear), chosen by the
// file extension, written to a temporary file and renamed so no half-written file is left.
#include <string>
#include <vector>

namespace bubble {

struct ImageWriteOptions {
    int png_bits = 8; // 8 or 16
};

// `rgba` holds linear RGBA floats, row-major from the top-left.
// Throws std::runtime_error naming the file on failure.
void writeImage(const std::string& path, int width, int height, const std::vector<float>& rgba,
                const ImageWriteOptions& options = {});

// The sRGB transfer function (IEC 61966-2-1) on one linear channel value.
float linearToSrgb(float linear);

} // namespace bubble
