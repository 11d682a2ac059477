#include "film/colorimetry.h"

#include <algorithm>

namespace bubble {

namespace {
// IEC 61966-2-1 (sRGB), XYZ (D65 white) to linear RGB.
constexpr double kXyzToSrgb[3][3] = {
    {3.2406, -1.5372, -0.4986},
    {-0.9689, 1.8758, 0.0415},
    {0.0557, -0.2040, 1.0570},
};
} // namespace

Rgb xyzToLinearSrgb(const Xyz& xyz) {
    Rgb rgb{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) rgb[r] += kXyzToSrgb[r][c] * xyz[c];
    return rgb;
}

Colorimetry::Colorimetry(const std::string& illuminant, Observer observer)
    : Colorimetry(loadIlluminant(illuminant), illuminant, observer) {}

Colorimetry::Colorimetry(const Spectrum& illuminant, const std::string& name, Observer observer) : illuminant_(illuminant) {
    const ColourMatchingFunctions cmf = loadColourMatchingFunctions(observer);
    double y_white = 0;
    for (int i = 0; i < kSpectrumSamples; ++i) y_white += illuminant_[i] * cmf.y[i];
    if (!(y_white > 0)) throw SpectralDataError("illuminant '" + name + "' has no power in 380-780 nm");
    const double k = 1.0 / y_white; // a perfect reflector gets Y = 1
    for (int i = 0; i < kSpectrumSamples; ++i) {
        const Xyz w{k * illuminant_[i] * cmf.x[i], k * illuminant_[i] * cmf.y[i], k * illuminant_[i] * cmf.z[i]};
        const Rgb rgb = xyzToLinearSrgb(w);
        for (int c = 0; c < 3; ++c) {
            xyz_weights_[c][i] = w[c];
            rgb_weights_[c][i] = rgb[c];
            channel_response_[c][i] = std::max(0.0, rgb[c]);
        }
    }
    for (auto& response : channel_response_) {
        double sum = 0;
        for (double v : response) sum += v;
        for (double& v : response) v /= sum;
    }
}

Xyz Colorimetry::xyzOfReflectance(const Spectrum& reflectance) const {
    Xyz xyz{};
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < kSpectrumSamples; ++i) xyz[c] += xyz_weights_[c][i] * reflectance[i];
    return xyz;
}

} // namespace bubble
