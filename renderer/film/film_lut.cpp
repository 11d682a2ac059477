#include "film/film_lut.h"

#include "base/parallel_for.h"

#include <algorithm>
#include <memory>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace bubble {

Spectrum filmReflectanceSpectrum(double thickness_nm, double cos_theta, double ior) {
    Spectrum kr{};
    for (int i = 0; i < kSpectrumSamples; ++i)
        kr[i] = filmReflectance(thickness_nm, cos_theta, wavelengthNm(i), ior).unpolarised();
    return kr;
}

Rgb filmHighlightRgb(const Colorimetry& colorimetry, double thickness_nm, double cos_theta, double ior) {
    return colorimetry.rgbOfReflectance(filmReflectanceSpectrum(thickness_nm, cos_theta, ior));
}

Rgb intoGamut(const Rgb& rgb) {
    const double lowest = std::min({rgb[0], rgb[1], rgb[2]});
    if (lowest >= 0) return rgb;
    const double y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2]; // IEC 61966-2-1 luminance
    if (!(y > 0)) return {0, 0, 0};
    const double t = -lowest / (y - lowest); // mix(rgb, grey, t) has its lowest channel at 0
    Rgb out;
    for (int c = 0; c < 3; ++c) out[c] = std::max(0.0, rgb[c] + t * (y - rgb[c]));
    return out;
}

Rgb filmEnvironmentReflectance(const Colorimetry& colorimetry, double thickness_nm, double cos_theta, double ior) {
    const Spectrum kr = filmReflectanceSpectrum(thickness_nm, cos_theta, ior);
    Rgb out{};
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < kSpectrumSamples; ++i) out[c] += colorimetry.channelResponse()[c][i] * kr[i];
    return out;
}

namespace {

// The integration weights in single precision, for the bake's 8-wide inner loops.
struct BakeWeights {
    alignas(32) float highlight[3][kSpectrumSamples];
    alignas(32) float environment[3][kSpectrumSamples];
};

// One row of level 0 (fixed cos theta, every thickness). The phase is linear in thickness, so
// cos(delta) and sin(delta) advance by a fixed rotation per column for each wavelength, with no
// trigonometry in the inner loop; they are re-anchored from double precision every 256 columns
// (the float recurrence drifts ~1e-5 by then). Single precision here (the tables are stored as
// half floats); filmReflectance stays double.
__attribute__((always_inline)) inline void bakeRowBody(const BakeWeights& w, const FilmLutParams& p, double cos_theta, float* highlight, float* environment) {
    const FresnelAmplitudes a = fresnelAirFilm(cos_theta, p.ior);
    const double step_nm = p.max_thickness_nm / (p.thickness_samples - 1);
    alignas(32) float c[kSpectrumSamples], s[kSpectrumSamples], cd[kSpectrumSamples], sd[kSpectrumSamples];
    alignas(32) float kr[kSpectrumSamples];
    for (int l = 0; l < kSpectrumSamples; ++l) {
        const double d_phase = filmPhase(step_nm, wavelengthNm(l), p.ior, a.cos_t);
        cd[l] = float(std::cos(d_phase));
        sd[l] = float(std::sin(d_phase));
    }
    // Airy for both polarisations with one division: k_r = (Ns/Ds + Np/Dp) / 2,
    // N = 2r^2(1 - cos d), D = (1 - r^2)^2 + N.
    const float rs2 = float(a.rs * a.rs), rp2 = float(a.rp * a.rp);
    const float ts2 = (1 - rs2) * (1 - rs2), tp2 = (1 - rp2) * (1 - rp2);
    for (int i = 0; i < p.thickness_samples; ++i) {
        if (i % 256 == 0) {
            for (int l = 0; l < kSpectrumSamples; ++l) {
                const double phase = filmPhase(step_nm * i, wavelengthNm(l), p.ior, a.cos_t);
                c[l] = float(std::cos(phase));
                s[l] = float(std::sin(phase));
            }
        }
#pragma omp simd
        for (int l = 0; l < kSpectrumSamples; ++l) {
            const float one_minus_c = 1.0f - c[l];
            const float ns = 2.0f * rs2 * one_minus_c, np = 2.0f * rp2 * one_minus_c;
            const float ds = ts2 + ns, dp = tp2 + np;
            // den = 0 only with no film at grazing incidence, where the numerator is 0 too:
            // a floor keeps 0/0 out and the loop branch-free (so it vectorises).
            const float den = std::max(ds * dp, 1e-30f);
            kr[l] = 0.5f * (ns * dp + np * ds) / den;
        }
        for (int ch = 0; ch < 3; ++ch) {
            float hs = 0, es = 0;
#pragma omp simd reduction(+ : hs, es)
            for (int l = 0; l < kSpectrumSamples; ++l) {
                hs += w.highlight[ch][l] * kr[l];
                es += w.environment[ch][l] * kr[l];
            }
            highlight[i * 4 + ch] = hs;
            environment[i * 4 + ch] = es;
        }
        highlight[i * 4 + 3] = environment[i * 4 + 3] = 1.0f;
#pragma omp simd
        for (int l = 0; l < kSpectrumSamples; ++l) { // advance by one thickness step
            const float cn = c[l] * cd[l] - s[l] * sd[l];
            s[l] = s[l] * cd[l] + c[l] * sd[l];
            c[l] = cn;
        }
    }
}

// The same loops compiled for AVX2+FMA, used where the processor has them.
__attribute__((target("avx2,fma"))) void bakeRowAvx2(const BakeWeights& w, const FilmLutParams& p, double cos_theta,
                                                      float* highlight, float* environment) {
    bakeRowBody(w, p, cos_theta, highlight, environment);
}

void bakeRowBaseline(const BakeWeights& w, const FilmLutParams& p, double cos_theta, float* highlight,
                     float* environment) {
    bakeRowBody(w, p, cos_theta, highlight, environment);
}

// The next mip level: each texel the mean of the (up to) 2x2 texels it covers.
void downsample(const std::vector<float>& src, int sw, int sh, std::vector<float>& dst, int dw, int dh) {
    dst.assign(size_t(dw) * dh * 4, 0.0f);
    for (int y = 0; y < dh; ++y)
        for (int x = 0; x < dw; ++x) {
            const int x0 = std::min(2 * x, sw - 1), x1 = std::min(2 * x + 1, sw - 1);
            const int y0 = std::min(2 * y, sh - 1), y1 = std::min(2 * y + 1, sh - 1);
            for (int ch = 0; ch < 4; ++ch)
                dst[(size_t(y) * dw + x) * 4 + ch] =
                    0.25f * (src[(size_t(y0) * sw + x0) * 4 + ch] + src[(size_t(y0) * sw + x1) * 4 + ch] +
                             src[(size_t(y1) * sw + x0) * 4 + ch] + src[(size_t(y1) * sw + x1) * 4 + ch]);
        }
}

} // namespace

FilmLuts bakeFilmLuts(const Colorimetry& colorimetry, const FilmLutParams& params) {
    if (params.thickness_samples < 2 || params.angle_samples < 2 || !(params.max_thickness_nm > 0) ||
        !(params.ior > 1.0))
        throw std::invalid_argument("bakeFilmLuts: bad table parameters");
    auto weights = std::make_unique<BakeWeights>();
    for (int ch = 0; ch < 3; ++ch)
        for (int l = 0; l < kSpectrumSamples; ++l) {
            weights->highlight[ch][l] = float(colorimetry.rgbWeights()[ch][l]);
            weights->environment[ch][l] = float(colorimetry.channelResponse()[ch][l]);
        }

    FilmLuts luts;
    luts.params = params;
    FilmLutLevel base;
    base.width = params.thickness_samples;
    base.height = params.angle_samples;
    base.highlight.resize(size_t(base.width) * base.height * 4);
    base.environment.resize(base.highlight.size());

    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    const auto bakeRow = avx2 ? bakeRowAvx2 : bakeRowBaseline;
    parallelFor(size_t(base.height), [&](size_t row) {
        bakeRow(*weights, params, luts.cosThetaAt(int(row)), &base.highlight[base.texel(int(row), 0)],
                &base.environment[base.texel(int(row), 0)]);
    });

    for (size_t i = 0; i < base.highlight.size(); i += 4) {
        const Rgb mapped = intoGamut({base.highlight[i], base.highlight[i + 1], base.highlight[i + 2]});
        for (int c = 0; c < 3; ++c) base.highlight[i + c] = float(mapped[c]);
    }
    luts.levels.push_back(std::move(base));
    while (luts.levels.back().width > 1 || luts.levels.back().height > 1) {
        const FilmLutLevel& prev = luts.levels.back();
        FilmLutLevel next;
        next.width = std::max(1, prev.width / 2);
        next.height = std::max(1, prev.height / 2);
        downsample(prev.highlight, prev.width, prev.height, next.highlight, next.width, next.height);
        downsample(prev.environment, prev.width, prev.height, next.environment, next.width, next.height);
        luts.levels.push_back(std::move(next));
    }
    return luts;
}

Rgb FilmLuts::lookup(FilmTable table, double thickness_nm, double cos_theta, int level) const {
    const FilmLutLevel& lv = levels.at(size_t(level));
    const std::vector<float>& data = table == FilmTable::Highlight ? lv.highlight : lv.environment;
    const gpu::vec2 uv = gpu::filmLutUv(float(thickness_nm), float(cos_theta),
                                        gpu::vec4(params.thickness_samples, params.angle_samples, params.max_thickness_nm, 0));
    // Texture-space coordinates of this level, texel centres at +0.5 (VK_FILTER_LINEAR, clamp to edge).
    const double x = double(uv.x) * lv.width - 0.5;
    const double y = double(uv.y) * lv.height - 0.5;
    const int x0 = std::clamp(int(std::floor(x)), 0, lv.width - 1);
    const int y0 = std::clamp(int(std::floor(y)), 0, lv.height - 1);
    const int x1 = std::min(x0 + 1, lv.width - 1);
    const int y1 = std::min(y0 + 1, lv.height - 1);
    const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
    Rgb out{};
    for (int ch = 0; ch < 3; ++ch) {
        const double a = data[lv.texel(y0, x0) + ch] * (1 - fx) + data[lv.texel(y0, x1) + ch] * fx;
        const double b = data[lv.texel(y1, x0) + ch] * (1 - fx) + data[lv.texel(y1, x1) + ch] * fx;
        out[ch] = a * (1 - fy) + b * fy;
    }
    return out;
}

} // namespace bubble
