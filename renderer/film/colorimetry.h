#pragma once
// From spectra to colour: CIE XYZ under an illuminant, normalised so a perfect reflector has
// Y = 1, and linear sRGB through the IEC 61966-2-1 matrix.
#include "film/spectrum.h"

#include <array>

namespace bubble {

using Rgb = std::array<double, 3>;
using Xyz = std::array<double, 3>;

Rgb xyzToLinearSrgb(const Xyz& xyz);

class Colorimetry {
public:
    // `illuminant`: a CIE name colord ships (D65, A, F2, ...) or a two-column SPD file.
    explicit Colorimetry(const std::string& illuminant = "D65", Observer observer = Observer::Cie1931_2deg);
    // An illuminant already loaded; `name` is for messages.
    Colorimetry(const Spectrum& illuminant, const std::string& name, Observer observer);

    // Colour of light from the illuminant reflected with spectral reflectance R(lambda).
    Xyz xyzOfReflectance(const Spectrum& reflectance) const;
    Rgb rgbOfReflectance(const Spectrum& reflectance) const { return xyzToLinearSrgb(xyzOfReflectance(reflectance)); }

    // Per-sample weights w such that sum_i w[i] R[i] is the XYZ (or RGB) of reflectance R:
    // the integral against the illuminant and the matching functions, with the normalisation.
    const std::array<Spectrum, 3>& xyzWeights() const { return xyz_weights_; }
    const std::array<Spectrum, 3>& rgbWeights() const { return rgb_weights_; }

    // The environment table's per-channel spectral response (see film_lut.h): the illuminant
    // times the positive part of channel c's sRGB matching function, normalised to sum 1.
    const std::array<Spectrum, 3>& channelResponse() const { return channel_response_; }

    const Spectrum& illuminant() const { return illuminant_; }

private:
    Spectrum illuminant_;
    std::array<Spectrum, 3> xyz_weights_;
    std::array<Spectrum, 3> rgb_weights_;
    std::array<Spectrum, 3> channel_response_;
};

} // namespace bubble
