#pragma once
// The two film tables over (thickness, cos theta) that the render pass samples:
//  - highlight: linear sRGB of the light source's spectrum reflected by the film,
//    sum over lambda of S(lambda) k_r(lambda) (x,y,z)(lambda), normalised so a perfect
//    reflector gives Y = 1, then the IEC 61966-2-1 matrix, then intoGamut (no channel below
//    0). It is the colour of the light's reflection for unit light intensity.
//  - environment: the per-channel reflectance k_r^c for an RGB environment map,
//    k_r^c = sum_lambda k_r(lambda) w_c(lambda) / sum_lambda w_c(lambda), with
//    w_c(lambda) = S(lambda) max(0, rbar_c(lambda)), rbar_c the CIE 1931 matching functions
//    taken to linear sRGB: channel c's spectral response under the illuminant. Being a weighted
//    mean of k_r it stays in [0, 1], so 1 - k_r^c is a valid per-channel transmittance.
// Both carry a mip chain (2x2 box averages) so the render pass can prefilter along thickness:
// where a pixel covers a range of thicknesses it samples a coarser level, which averages the
// colours instead of aliasing into false ones.
#include "film/colorimetry.h"
#include "film/thin_film.h"

#include "common/film_lut.h"

#include <string>
#include <vector>

namespace bubble {

struct FilmLutParams {
    int thickness_samples = 2048;
    int angle_samples = 128;
    double max_thickness_nm = 3000.0;
    double ior = kDefaultFilmIor;
};

// Direct evaluations, in double precision, that the tables tabulate.
Spectrum filmReflectanceSpectrum(double thickness_nm, double cos_theta, double ior);
// Unclipped: saturated interference colours lie outside sRGB (a negative channel).
Rgb filmHighlightRgb(const Colorimetry& colorimetry, double thickness_nm, double cos_theta, double ior);
// A linear sRGB colour moved into the gamut: towards the grey of the same luminance (Y), just
// far enough that no channel is negative. That keeps Y and the hue (the colour stays on the
// line through the white point in the chromaticity plane), and leaves in-gamut colours as they
// are; a colour of no luminance becomes black. The highlight table holds these: negative light
// drew a cyan rim round the sun's highlight.
Rgb intoGamut(const Rgb& rgb);
Rgb filmEnvironmentReflectance(const Colorimetry& colorimetry, double thickness_nm, double cos_theta, double ior);

// One mip level of both tables: RGBA floats (A = 1), rows of cos(theta), columns of thickness.
struct FilmLutLevel {
    int width = 0;
    int height = 0;
    std::vector<float> highlight;
    std::vector<float> environment;
    size_t texel(int row, int column) const { return (size_t(row) * width + column) * 4; }
};

enum class FilmTable { Highlight, Environment };

struct FilmLuts {
    FilmLutParams params;
    std::vector<FilmLutLevel> levels; // levels[0] is full size

    double thicknessAt(int column) const {
        return params.max_thickness_nm * column / (params.thickness_samples - 1);
    }
    double cosThetaAt(int row) const { return double(row) / (params.angle_samples - 1); }
    // Bilinear lookup in one level with the GPU sampler's convention (texel centres, clamp to edge).
    Rgb lookup(FilmTable table, double thickness_nm, double cos_theta, int level = 0) const;
};

// Bakes both tables on all CPU cores.
FilmLuts bakeFilmLuts(const Colorimetry& colorimetry, const FilmLutParams& params = {});

} // namespace bubble
