// PNG and EXR output: encoding, bit depth, and atomic writes that leave nothing behind on failure.
#include "render/image_output.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>

namespace bubble {
namespace {

namespace fs = std::filesystem;

fs::path scratchDir() {
    auto dir = fs::temp_directory_path() / ("bubble_image_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

std::vector<float> readBack(const fs::path& path, OIIO::ImageSpec& spec) {
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1); // read PNG alpha as stored, not premultiplied
    auto in = OIIO::ImageInput::open(path.string(), &config);
    EXPECT_TRUE(in) << OIIO::geterror();
    spec = in->spec();
    std::vector<float> pixels(size_t(spec.width) * spec.height * spec.nchannels);
    in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data());
    return pixels;
}

TEST(ImageOutput, SrgbTransferFunctionKnownValues) {
    EXPECT_FLOAT_EQ(linearToSrgb(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(linearToSrgb(1.0f), 1.0f);
    EXPECT_NEAR(linearToSrgb(0.0031308f), 0.04045f, 1e-5); // the segment joint
    EXPECT_NEAR(linearToSrgb(0.5f), 0.735357f, 1e-5);      // 1.055 * 0.5^(1/2.4) - 0.055
    EXPECT_FLOAT_EQ(linearToSrgb(4.0f), 1.0f);              // clipped
}

TEST(ImageOutput, PngIsSrgbEncoded8And16Bit) {
    const auto dir = scratchDir();
    const std::vector<float> rgba = {0.5f, 0.0f, 1.0f, 1.0f, 0.2140f, 1.0f, 0.0f, 0.5f};
    for (int bits : {8, 16}) {
        const auto path = dir / ("px" + std::to_string(bits) + ".png");
        writeImage(path.string(), 2, 1, rgba, {bits});
        OIIO::ImageSpec spec;
        const auto px = readBack(path, spec);
        EXPECT_EQ(spec.format, bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
        const float tol = bits == 8 ? 0.5f / 255 : 0.5f / 65535;
        EXPECT_NEAR(px[0], 0.735357f, tol + 1e-6f);
        EXPECT_NEAR(px[2], 1.0f, tol + 1e-6f);
        EXPECT_NEAR(px[4], linearToSrgb(0.2140f), tol + 1e-6f);
        EXPECT_NEAR(px[7], 0.5f, tol + 1e-6f); // alpha stays linear
    }
    fs::remove_all(dir);
}

TEST(ImageOutput, ExrIsLinearHalf) {
    const auto dir = scratchDir();
    const std::vector<float> rgba = {0.5f, 2.0f, 16.0f, 1.0f};
    const auto path = dir / "hdr.exr";
    writeImage(path.string(), 1, 1, rgba);
    OIIO::ImageSpec spec;
    const auto px = readBack(path, spec);
    EXPECT_EQ(spec.format, OIIO::TypeDesc::HALF);
    EXPECT_FLOAT_EQ(px[0], 0.5f);
    EXPECT_FLOAT_EQ(px[1], 2.0f); // above 1: HDR survives
    EXPECT_FLOAT_EQ(px[2], 16.0f);
    fs::remove_all(dir);
}

TEST(ImageOutput, FailuresLeaveNoFile) {
    const auto dir = scratchDir();
    EXPECT_THROW(writeImage((dir / "x.bmp").string(), 1, 1, {0, 0, 0, 1}), std::runtime_error);
    EXPECT_THROW(writeImage((dir / "x.png").string(), 2, 2, {0, 0, 0, 1}), std::runtime_error);
    EXPECT_TRUE(fs::is_empty(dir));
    fs::remove_all(dir);
}

} // namespace
} // namespace bubble
