// Thin-film optics and colour: the closed form against an independent wave sum, energy
// conservation, the limits, colorimetry normalisation, the tables against direct evaluation,
// and bad spectral data.
#include "film/film_lut.h"

#include <gtest/gtest.h>

#include <complex>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>

namespace bubble {
namespace {

using cd = std::complex<double>;

// Explicit sum of the first `waves` reflected waves for one polarisation with air/film
// amplitude r: r, then each wave that entered the film (t t' = 1 - r^2, Stokes) and bounced
// k more times inside (film/air amplitude -r), phase delta per round trip.
cd reflectedWaveSum(double r, double delta, int waves) {
    const cd round_trip = std::polar(1.0, delta);
    cd sum = r;
    cd wave = (1.0 - r * r) * (-r) * round_trip;
    for (int k = 0; k < waves; ++k) {
        sum += wave;
        wave *= r * r * round_trip;
    }
    return sum;
}

cd transmittedWaveSum(double r, double delta, int waves) {
    const cd round_trip = std::polar(1.0, delta);
    cd sum = 0, wave = 1.0 - r * r;
    for (int k = 0; k < waves; ++k) {
        sum += wave;
        wave *= r * r * round_trip;
    }
    return sum;
}

struct Case {
    double thickness, cos_i, wavelength, ior;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> d(0, 3000), c(0.02, 1), l(380, 780), n(1.2, 1.6);
    for (int i = 0; i < 200; ++i) out.push_back({d(rng), c(rng), l(rng), n(rng)});
    return out;
}

TEST(ThinFilm, ClosedFormEqualsExplicitWaveSum) {
    for (const Case& k : cases()) {
        const FresnelAmplitudes a = fresnelAirFilm(k.cos_i, k.ior);
        const double delta = filmPhase(k.thickness, k.wavelength, k.ior, a.cos_t);
        const FilmReflectance closed = filmReflectance(k.thickness, k.cos_i, k.wavelength, k.ior);
        EXPECT_NEAR(std::norm(reflectedWaveSum(a.rs, delta, 400)), closed.rs, 1e-12) << k.thickness << " " << k.cos_i;
        EXPECT_NEAR(std::norm(reflectedWaveSum(a.rp, delta, 400)), closed.rp, 1e-12) << k.thickness << " " << k.cos_i;
    }
}

TEST(ThinFilm, ReflectedPlusTransmittedIsOne) {
    for (const Case& k : cases()) {
        const FresnelAmplitudes a = fresnelAirFilm(k.cos_i, k.ior);
        const double delta = filmPhase(k.thickness, k.wavelength, k.ior, a.cos_t);
        const FilmReflectance f = filmReflectance(k.thickness, k.cos_i, k.wavelength, k.ior);
        // T from the transmitted waves alone, an independent sum.
        EXPECT_NEAR(f.rs + std::norm(transmittedWaveSum(a.rs, delta, 400)), 1.0, 1e-12);
        EXPECT_NEAR(f.rp + std::norm(transmittedWaveSum(a.rp, delta, 400)), 1.0, 1e-12);
        EXPECT_DOUBLE_EQ(f.unpolarised() + f.transmittance(), 1.0);
    }
}

TEST(ThinFilm, FresnelAtNormalIncidenceAndSnell) {
    const FresnelAmplitudes a = fresnelAirFilm(1.0, 1.33);
    EXPECT_NEAR(a.rs, (1 - 1.33) / (1 + 1.33), 1e-15);
    EXPECT_NEAR(std::abs(a.rp), std::abs(a.rs), 1e-15); // s and p agree at normal incidence
    const double theta = 0.7;
    const FresnelAmplitudes b = fresnelAirFilm(std::cos(theta), 1.5);
    EXPECT_NEAR(std::sqrt(1 - b.cos_t * b.cos_t) * 1.5, std::sin(theta), 1e-14); // n sin t = sin i
    // Brewster's angle: tan(theta_B) = n gives rp = 0.
    EXPECT_NEAR(fresnelAirFilm(std::cos(std::atan(1.33)), 1.33).rp, 0.0, 1e-14);
}

TEST(ThinFilm, BlackFilmReflectsNothing) {
    for (double cos_i : {1.0, 0.5, 0.1})
        for (double l : {400.0, 550.0, 700.0}) {
            EXPECT_EQ(filmReflectance(0.0, cos_i, l).unpolarised(), 0.0);
            const double r_01 = filmReflectance(0.1, cos_i, l).unpolarised();
            const double r_0001 = filmReflectance(0.001, cos_i, l).unpolarised();
            EXPECT_LT(r_01, 1e-4);
            EXPECT_NEAR(r_0001 / r_01, 1e-4, 1e-6); // R ~ d^2 as the film vanishes
        }
    EXPECT_EQ(filmReflectance(0.0, 0.0, 550.0).unpolarised(), 0.0); // grazing, no film: not NaN
}

TEST(ThinFilm, QuarterWaveMaximumAtNormalIncidence) {
    const double n = 1.33, l = 550;
    const double r = (1 - n) / (1 + n);
    const double expected = 4 * r * r / ((1 + r * r) * (1 + r * r));
    const double quarter = l / (4 * n);
    EXPECT_NEAR(filmReflectance(quarter, 1.0, l, n).unpolarised(), expected, 1e-14);
    EXPECT_NEAR(filmReflectance(3 * quarter, 1.0, l, n).unpolarised(), expected, 1e-14);
    // ... and it is the maximum over a whole period of thickness.
    double best = 0, best_d = 0;
    for (int i = 0; i <= 20000; ++i) {
        const double d = 2 * quarter * i / 20000;
        const double R = filmReflectance(d, 1.0, l, n).unpolarised();
        if (R > best) best = R, best_d = d;
    }
    EXPECT_NEAR(best, expected, 1e-9);
    EXPECT_NEAR(best_d, quarter, 2 * quarter / 20000);
}

TEST(ThinFilm, ThickFilmFringesAverageToTheIncoherentSum) {
    const double l = 600;
    for (double cos_i : {1.0, 0.6, 0.2}) {
        const double n = 1.33;
        const FresnelAmplitudes a = fresnelAirFilm(cos_i, n);
        // One full period of delta at about 100 um, sampled evenly.
        const double period = l / (2 * n * a.cos_t);
        const int samples = 4096;
        double rs = 0, rp = 0;
        for (int i = 0; i < samples; ++i) {
            const FilmReflectance f = filmReflectance(100000 + period * i / samples, cos_i, l, n);
            rs += f.rs / samples;
            rp += f.rp / samples;
        }
        auto incoherent = [](double r) { return 2 * r * r / (1 + r * r); };
        EXPECT_NEAR(rs, incoherent(a.rs), 1e-9) << cos_i;
        EXPECT_NEAR(rp, incoherent(a.rp), 1e-9) << cos_i;
    }
}

TEST(Colorimetry, PerfectReflectorUnderD65IsWhiteWithYOne) {
    const Colorimetry c("D65");
    Spectrum one;
    one.fill(1.0);
    const Xyz xyz = c.xyzOfReflectance(one);
    EXPECT_NEAR(xyz[1], 1.0, 1e-12);
    // The D65 white point (0.9505, 1, 1.089) and sRGB white, within the 5 nm data and 4-digit matrix.
    EXPECT_NEAR(xyz[0], 0.9505, 2e-3);
    EXPECT_NEAR(xyz[2], 1.0891, 2e-3);
    for (double v : c.rgbOfReflectance(one)) EXPECT_NEAR(v, 1.0, 5e-3);
    Spectrum none{};
    for (double v : c.rgbOfReflectance(none)) EXPECT_EQ(v, 0.0);
}

TEST(Colorimetry, OtherIlluminantsKeepYOneAndTheirColour) {
    Spectrum one;
    one.fill(1.0);
    const Rgb a = Colorimetry("A").rgbOfReflectance(one); // incandescent: warm
    EXPECT_NEAR(Colorimetry("A").xyzOfReflectance(one)[1], 1.0, 1e-12);
    EXPECT_GT(a[0], a[1]);
    EXPECT_GT(a[1], a[2]);
    const Rgb d65_10 = Colorimetry("d65", Observer::Cie1964_10deg).rgbOfReflectance(one);
    for (double v : d65_10) EXPECT_NEAR(v, 1.0, 0.03); // the 10-degree observer is close to white too
}

TEST(Colorimetry, ChannelResponsesAreNormalisedAndPositive) {
    const Colorimetry c("D65");
    for (const auto& w : c.channelResponse()) {
        double sum = 0;
        for (double v : w) {
            EXPECT_GE(v, 0.0);
            sum += v;
        }
        EXPECT_NEAR(sum, 1.0, 1e-12);
    }
    // Red responds at long wavelengths, blue at short.
    EXPECT_GT(c.channelResponse()[0][620 - kLambdaMinNm], c.channelResponse()[0][450 - kLambdaMinNm]);
    EXPECT_GT(c.channelResponse()[2][450 - kLambdaMinNm], c.channelResponse()[2][620 - kLambdaMinNm]);
}

class FilmTables : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        colorimetry_ = new Colorimetry("D65");
        luts_ = new FilmLuts(bakeFilmLuts(*colorimetry_));
    }
    static void TearDownTestSuite() {
        delete luts_;
        delete colorimetry_;
    }
    static Colorimetry* colorimetry_;
    static FilmLuts* luts_;
};
Colorimetry* FilmTables::colorimetry_ = nullptr;
FilmLuts* FilmTables::luts_ = nullptr;

TEST_F(FilmTables, GridPointsEqualDirectEvaluation) {
    for (int column : {0, 1, 77, 511, 1023})
        for (int row : {0, 5, 64, 127}) {
            const double d = luts_->thicknessAt(column), c = luts_->cosThetaAt(row);
            const Rgb h = intoGamut(filmHighlightRgb(*colorimetry_, d, c, luts_->params.ior));
            const Rgb e = filmEnvironmentReflectance(*colorimetry_, d, c, luts_->params.ior);
            const Rgb th = luts_->lookup(FilmTable::Highlight, d, c), te = luts_->lookup(FilmTable::Environment, d, c);
            for (int ch = 0; ch < 3; ++ch) {
                EXPECT_NEAR(th[ch], h[ch], 1e-5 + 1e-4 * std::abs(h[ch])) << d << " " << c;
                EXPECT_NEAR(te[ch], e[ch], 1e-5 + 1e-4 * std::abs(e[ch])) << d << " " << c;
            }
        }
}

TEST_F(FilmTables, LookupsBetweenSamplesFollowDirectEvaluation) {
    std::mt19937 rng(11);
    // The worst channel difference over 300 random lookups with thickness in [low, high).
    auto worstBetween = [&](double low, double high) {
        std::uniform_real_distribution<double> thickness(low, high), cosine(0.05, 1);
        double worst = 0;
        for (int i = 0; i < 300; ++i) {
            const double d = thickness(rng), c = cosine(rng);
            const Rgb direct = intoGamut(filmHighlightRgb(*colorimetry_, d, c, luts_->params.ior));
            const Rgb table = luts_->lookup(FilmTable::Highlight, d, c);
            for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(direct[ch] - table[ch]));
        }
        return worst;
    };
    // 1.47 nm and 1/127 steps: bilinear error stays far below a visible colour difference.
    EXPECT_LT(worstBetween(0, 1500), 2e-3);
    // The tables reach 3000 nm (what the chemomechanical film's bottom gathers): there the
    // colour turns faster with the angle, and the error is still small.
    ASSERT_GE(luts_->params.max_thickness_nm, 3000.0);
    EXPECT_LT(worstBetween(1500, 3000), 6e-3);
}

TEST_F(FilmTables, HighlightHoldsNoNegativeLight) {
    // Unclipped, the spectral colours leave the gamut (a negative channel).
    double unclipped_min = 0;
    for (int row : {0, 32, 64, 127})
        for (int column = 0; column < luts_->params.thickness_samples; column += 3)
            for (double v : filmHighlightRgb(*colorimetry_, luts_->thicknessAt(column), luts_->cosThetaAt(row), luts_->params.ior))
                unclipped_min = std::min(unclipped_min, v);
    std::printf("unclipped highlight minimum %.3f\n", unclipped_min);
    EXPECT_LT(unclipped_min, -0.01);
    for (const auto& level : luts_->levels)
        for (size_t i = 0; i < level.highlight.size(); i += 4)
            for (int ch = 0; ch < 3; ++ch) ASSERT_GE(level.highlight[i + ch], 0.0f);
}

TEST(Gamut, KeepsLuminanceAndInGamutColours) {
    const Rgb inside{0.2, 0.5, 0.1};
    EXPECT_EQ(intoGamut(inside), inside);
    // Worked out: Y = 0.2126 * 0.6 + 0.7152 * 0.3 - 0.0722 * 0.2 = 0.32768; t = 0.2 / 0.52768.
    const Rgb outside{0.6, 0.3, -0.2};
    const Rgb mapped = intoGamut(outside);
    const double y = 0.2126 * mapped[0] + 0.7152 * mapped[1] + 0.0722 * mapped[2];
    EXPECT_NEAR(y, 0.32768, 1e-9);
    EXPECT_NEAR(mapped[2], 0.0, 1e-12);
    EXPECT_NEAR(mapped[0], 0.6 + 0.2 / 0.52768 * (0.32768 - 0.6), 1e-9);
    // On the line through the grey: (mapped - Y) is (outside - Y) scaled, the hue's direction.
    const double scale = (mapped[0] - y) / (outside[0] - 0.32768);
    EXPECT_NEAR(mapped[1] - y, scale * (outside[1] - 0.32768), 1e-9);
    EXPECT_EQ(intoGamut({0.1, -0.5, 0.1}), (Rgb{0, 0, 0})); // no luminance: black
}

TEST_F(FilmTables, EnvironmentReflectanceIsAValidPerChannelReflectance) {
    for (const auto& level : luts_->levels)
        for (size_t i = 0; i < level.environment.size(); i += 4)
            for (int ch = 0; ch < 3; ++ch) {
                ASSERT_GE(level.environment[i + ch], 0.0f);
                ASSERT_LE(level.environment[i + ch], 1.0f + 1e-6f);
            }
    // Grazing incidence reflects everything; the black film nothing.
    for (double v : luts_->lookup(FilmTable::Environment, 800, 0.0)) EXPECT_NEAR(v, 1.0, 1e-5);
    for (double v : luts_->lookup(FilmTable::Environment, 0, 0.7)) EXPECT_NEAR(v, 0.0, 1e-7);
}

TEST_F(FilmTables, MipLevelsAreBoxAverages) {
    ASSERT_EQ(luts_->levels.size(), 12u); // 2048x128 down to 1x1
    const auto& l0 = luts_->levels[0];
    const auto& l1 = luts_->levels[1];
    EXPECT_EQ(l1.width, 1024);
    EXPECT_EQ(l1.height, 64);
    for (auto [x, y] : {std::pair{0, 0}, {100, 20}, {511, 63}})
        for (int ch = 0; ch < 3; ++ch) {
            const double mean = 0.25 * (l0.highlight[l0.texel(2 * y, 2 * x) + ch] + l0.highlight[l0.texel(2 * y, 2 * x + 1) + ch] +
                                        l0.highlight[l0.texel(2 * y + 1, 2 * x) + ch] +
                                        l0.highlight[l0.texel(2 * y + 1, 2 * x + 1) + ch]);
            EXPECT_NEAR(l1.highlight[l1.texel(y, x) + ch], mean, 1e-7);
        }
    // A thick film's fringes average out towards grey in coarse levels: the prefilter works.
    const auto& coarse = luts_->levels[6]; // 16 columns: ~94 nm per texel
    const size_t t = coarse.texel(coarse.height - 1, coarse.width - 1);
    const double r = coarse.highlight[t], g = coarse.highlight[t + 1], b = coarse.highlight[t + 2];
    EXPECT_LT(std::max({r, g, b}) - std::min({r, g, b}), 0.01);
}

class SpectralFiles : public ::testing::Test {
protected:
    std::filesystem::path write(const std::string& text) {
        path_ = std::filesystem::temp_directory_path() / ("bubble_spd_" + std::to_string(::getpid()) + ".txt");
        std::ofstream(path_) << text;
        return path_;
    }
    void TearDown() override { std::filesystem::remove(path_); }
    std::filesystem::path path_;
};

TEST_F(SpectralFiles, UserSpdIsReadAndResampled) {
    const auto path = write("# flat light\n350 1.0\n500, 2.0\n800\t1.0\n");
    const Spectrum s = loadIlluminant(path.string());
    EXPECT_NEAR(s[0], 1.0 + (380.0 - 350) / 150, 1e-12); // linear between 350 and 500
    EXPECT_NEAR(s[500 - kLambdaMinNm], 2.0, 1e-12);
    EXPECT_NEAR(s[650 - kLambdaMinNm], 1.5, 1e-12);
}

TEST_F(SpectralFiles, MalformedSpdNamesFileAndLine) {
    const auto expectError = [&](const std::string& text, const std::string& fragment) {
        const auto path = write(text);
        try {
            loadIlluminant(path.string());
            ADD_FAILURE() << "no error for: " << text;
        } catch (const SpectralDataError& e) {
            EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    expectError("380 1\n500 abc\n780 1\n", ":2: power 'abc' is not a number");
    expectError("380 1\n500 1 7\n", ":2: expected two columns");
    expectError("380 1\n370 1\n", ":2: wavelengths must increase");
    expectError("380 1\n500 -2\n", ":2: negative power");
    expectError("400 1\n700 1\n", "covers 400-700 nm");
    expectError("", "needs at least two samples");
}

TEST(Spectra, UnknownIlluminantListsTheKnownOnes) {
    try {
        loadIlluminant("D66");
        ADD_FAILURE();
    } catch (const SpectralDataError& e) {
        EXPECT_NE(std::string(e.what()).find("unknown illuminant 'D66'"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("D65"), std::string::npos);
    }
}

TEST(Spectra, ColordDataResampledToOneNanometre) {
    const Spectrum d65 = loadIlluminant("D65");
    EXPECT_NEAR(d65[560 - kLambdaMinNm], 1.0, 1e-12);                          // a 5 nm sample (normalised at 560)
    EXPECT_NEAR(d65[562 - kLambdaMinNm], 1.0 + 0.4 * (0.981671 - 1.0), 1e-12); // between samples
    const auto cmf = loadColourMatchingFunctions();
    EXPECT_NEAR(cmf.y[555 - kLambdaMinNm], 1.0, 1e-12);
}

} // namespace
} // namespace bubble
