// `bubble film`: design and check films: reflectance spectra, colours, and the lookup tables.
#include "app/commands.h"
#include "app/output_files.h"
#include "app/standard_output.h"
#include "film/film_lut.h"
#include "render/film_plot.h"
#include "render/image_output.h"
#include "scene/setting_ranges.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace bubble {

namespace {

const OptionSpec kIorOption{"--ior", "N", "film refractive index (default 1.33)"};
const OptionSpec kIlluminantOption{"--illuminant", "NAME|FILE", "light: a CIE illuminant (D65 default, A, D50, F2, ...) or a two-column SPD file"};
const OptionSpec kObserverOption{"--observer", "2|10", "CIE 1931 2-degree (default) or CIE 1964 10-degree observer"};
const OptionSpec kMaxRowsOption{"--max-rows", "N", "refuse to print more rows than this (default 10000000)"};

const CommandSpec kFilmSpec{"film", "reflectance|rgb|lut [options]",
                            "Design and check films.\n"
                            "  reflectance  CSV thickness_nm,cos_theta,wavelength_nm,R (R = (R_s + R_p) / 2)\n"
                            "  rgb          CSV thickness_nm,cos_theta,r,g,b: linear sRGB of the reflected light, unclipped\n"
                            "  lut          the two lookup tables as an EXR, and a labelled PNG chart\n"
                            "cos_theta is the cosine of the incidence angle in air. LIST is comma-separated;\n"
                            "thickness also takes START:STOP:STEP.",
                            {}, 1};

const CommandSpec kReflectanceSpec{"film reflectance", "--thickness-nm LIST --cos-theta LIST --wavelength-nm LIST [--ior N]",
                                   "Energy reflectance of the film, one CSV row per combination (thickness outermost).",
                                   {{"--thickness-nm", "LIST", "film thicknesses, nm (>= 0)"},
                                    {"--cos-theta", "LIST", "cosines of the incidence angle, in [0, 1]"},
                                    {"--wavelength-nm", "LIST", "wavelengths, nm, in 360-830"},
                                    kIorOption, kMaxRowsOption},
                                   0};

const CommandSpec kRgbSpec{"film rgb", "--thickness-nm START:STOP:STEP|LIST --cos-theta LIST [options]",
                           "Linear sRGB of the light reflected by the film; a perfect mirror gives the light's colour with Y = 1.",
                           {{"--thickness-nm", "RANGE|LIST", "film thicknesses, nm (>= 0)"},
                            {"--cos-theta", "LIST", "cosines of the incidence angle, in [0, 1]"},
                            kIorOption, kIlluminantOption, kObserverOption, kMaxRowsOption},
                           0};

// The help's defaults are the bake's own (FilmLutParams).
const FilmLutParams kLutDefaults{};
const CommandSpec kLutSpec{"film lut", "--out FILE.exr [--plot FILE.png] [options]",
                           "Bake the lookup tables the renderer uses and write them: an EXR with channels\n"
                           "highlight.{R,G,B} and environment.{R,G,B}, columns = thickness 0..max, rows = cos theta 0..1.",
                           {{"--out", "FILE.exr", "where to write the tables"},
                            {"--plot", "FILE.png", "also write a labelled chart of the colours"},
                            {"--max-thickness-nm", "NM", "thickness range of the table (default " + settingNumber(kLutDefaults.max_thickness_nm) + ")"},
                            {"--thickness-samples", "N", "columns (default " + std::to_string(kLutDefaults.thickness_samples) + ")"},
                            {"--angle-samples", "N", "rows (default " + std::to_string(kLutDefaults.angle_samples) + ")"},
                            kIorOption, kIlluminantOption, kObserverOption, kMaxRowsOption},
                           0};

double parseNumber(const std::string& option, const std::string& text) {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v))
        throw UsageError(option + ": '" + text + "' is not a number");
    return v;
}

std::vector<double> parseList(const std::string& option, const std::string& text, bool allow_range) {
    std::vector<double> values;
    if (allow_range && text.find(':') != std::string::npos) {
        std::vector<std::string> parts;
        std::stringstream ss(text);
        for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
        if (parts.size() != 3) throw UsageError(option + ": '" + text + "' is not START:STOP:STEP");
        const double start = parseNumber(option, parts[0]), stop = parseNumber(option, parts[1]),
                     step = parseNumber(option, parts[2]);
        if (!(step > 0)) throw UsageError(option + ": step must be positive in '" + text + "'");
        if (stop < start) throw UsageError(option + ": STOP is below START in '" + text + "'");
        const double count = std::floor((stop - start) / step + 1e-9) + 1;
        if (count > 1e6) throw UsageError(option + ": '" + text + "' gives more than a million values");
        for (int i = 0; i < int(count); ++i) values.push_back(start + i * step);
        return values;
    }
    std::stringstream ss(text);
    for (std::string item; std::getline(ss, item, ',');) {
        if (item.empty()) throw UsageError(option + ": empty item in list '" + text + "'");
        values.push_back(parseNumber(option, item));
    }
    if (values.empty() || text.back() == ',') throw UsageError(option + ": empty item in list '" + text + "'");
    return values;
}

std::vector<double> requiredList(const ParsedArgs& args, const std::string& option, bool allow_range, double lo,
                                 double hi, const char* range_text) {
    const auto text = args.get(option);
    if (!text) throw UsageError(option + " is required");
    auto values = parseList(option, *text, allow_range);
    for (double v : values)
        if (v < lo || v > hi) {
            std::ostringstream msg;
            msg << option << ": " << v << " is outside " << range_text;
            throw UsageError(msg.str());
        }
    return values;
}

double iorOption(const ParsedArgs& args) {
    const double ior = args.number("--ior", kDefaultFilmIor);
    if (!(ior > 1.0 && ior <= 4.0)) throw UsageError("--ior: " + args.getOr("--ior", "") + " is outside (1, 4]");
    return ior;
}

Colorimetry colorimetryOption(const ParsedArgs& args) {
    const std::string observer = args.getOr("--observer", "2");
    if (observer != "2" && observer != "10") throw UsageError("--observer: must be 2 or 10, got '" + observer + "'");
    // Only the illuminant's own problems are the flag's: the matching functions are the data
    // folder's, and without the flag the default D65 is too.
    const std::string name = args.getOr("--illuminant", "D65");
    Spectrum illuminant;
    try {
        illuminant = loadIlluminant(name);
    } catch (const SpectralDataError& e) {
        throw UsageError(args.has("--illuminant") ? std::string("--illuminant: ") + e.what() : e.what());
    }
    try {
        return Colorimetry(illuminant, name, observer == "2" ? Observer::Cie1931_2deg : Observer::Cie1964_10deg);
    } catch (const SpectralDataError& e) {
        throw UsageError(e.what());
    }
}

// The lists' product is the work: refuse it up front rather than print for hours.
void checkRowCount(const ParsedArgs& args, double rows) {
    const long limit = args.integer("--max-rows", 10000000, 1, 1L << 50);
    if (rows > double(limit)) {
        char text[160];
        std::snprintf(text, sizeof text, "the lists make %.4g rows, over the limit of %ld (raise it with --max-rows)", rows,
                      limit);
        throw UsageError(text);
    }
}

bool wantsHelp(const ParsedArgs& args, const CommandSpec& spec) {
    if (!args.has("--help")) return false;
    std::fputs(helpText(spec).c_str(), stdout);
    return true;
}

int runReflectance(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kReflectanceSpec, arguments);
    checkDeviceOptions(args);
    if (wantsHelp(args, kReflectanceSpec)) return kExitOk;
    const auto thickness = requiredList(args, "--thickness-nm", false, 0.0, 1e6, "[0, 1e6] nm");
    const auto cosines = requiredList(args, "--cos-theta", false, 0.0, 1.0, "[0, 1]");
    const auto wavelengths = requiredList(args, "--wavelength-nm", false, 360.0, 830.0,
                                          "the colour data's 360-830 nm");
    const double ior = iorOption(args);
    checkRowCount(args, double(thickness.size()) * double(cosines.size()) * double(wavelengths.size()));
    std::printf("thickness_nm,cos_theta,wavelength_nm,R\n");
    for (double d : thickness) {
        for (double c : cosines)
            for (double l : wavelengths)
                std::printf("%.10g,%.10g,%.10g,%.10g\n", d, c, l, filmReflectance(d, c, l, ior).unpolarised());
        checkStandardOutput(); // rows nobody receives are not worth computing
    }
    return kExitOk;
}

int runRgb(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kRgbSpec, arguments);
    checkDeviceOptions(args);
    if (wantsHelp(args, kRgbSpec)) return kExitOk;
    const auto thickness = requiredList(args, "--thickness-nm", true, 0.0, 1e6, "[0, 1e6] nm");
    const auto cosines = requiredList(args, "--cos-theta", false, 0.0, 1.0, "[0, 1]");
    const double ior = iorOption(args);
    const Colorimetry colorimetry = colorimetryOption(args);
    checkRowCount(args, double(thickness.size()) * double(cosines.size()));
    std::printf("thickness_nm,cos_theta,r,g,b\n");
    for (double d : thickness) {
        for (double c : cosines) {
            const Rgb rgb = filmHighlightRgb(colorimetry, d, c, ior);
            std::printf("%.10g,%.10g,%.8g,%.8g,%.8g\n", d, c, rgb[0], rgb[1], rgb[2]);
        }
        checkStandardOutput();
    }
    return kExitOk;
}

int runLut(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kLutSpec, arguments);
    checkDeviceOptions(args);
    if (wantsHelp(args, kLutSpec)) return kExitOk;
    const auto out = args.get("--out");
    if (!out) throw UsageError("--out FILE.exr is required");
    const auto plot = args.get("--plot");
    OutputFiles files; // every output checked before the first is written
    files.output("--out", *out, {".exr"});
    if (plot) files.output("--plot", *plot, {".png"});
    if (const auto illuminant = args.get("--illuminant"); illuminant && std::filesystem::exists(*illuminant))
        files.input("--illuminant", *illuminant); // an SPD file, not a CIE name
    FilmLutParams params;
    params.ior = iorOption(args);
    params.max_thickness_nm = args.number("--max-thickness-nm", params.max_thickness_nm);
    if (!(params.max_thickness_nm >= 10 && params.max_thickness_nm <= 100000))
        throw UsageError("--max-thickness-nm: must be in [10, 100000]");
    params.thickness_samples = int(args.integer("--thickness-samples", params.thickness_samples, 2, 16384));
    params.angle_samples = int(args.integer("--angle-samples", params.angle_samples, 2, 4096));
    const Colorimetry colorimetry = colorimetryOption(args);

    const auto start = std::chrono::steady_clock::now();
    const FilmLuts luts = bakeFilmLuts(colorimetry, params);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

    const FilmLutLevel& base = luts.levels[0];
    const int w = base.width, h = base.height;
    std::vector<float> pixels(size_t(w) * h * 6);
    for (int row = 0; row < h; ++row)
        for (int col = 0; col < w; ++col)
            for (int c = 0; c < 3; ++c) {
                pixels[(size_t(row) * w + col) * 6 + c] = base.highlight[base.texel(row, col) + c];
                pixels[(size_t(row) * w + col) * 6 + 3 + c] = base.environment[base.texel(row, col) + c];
            }
    const std::string illuminant = args.getOr("--illuminant", "D65");
    writeExrChannels(*out, w, h,
                     {"highlight.R", "highlight.G", "highlight.B", "environment.R", "environment.G", "environment.B"},
                     pixels,
                     {{"bubble:columns", "thickness_nm 0.." + std::to_string(params.max_thickness_nm)},
                      {"bubble:rows", "cos_theta 0..1"},
                      {"bubble:ior", std::to_string(params.ior)},
                      {"bubble:illuminant", illuminant}});
    std::printf("baked %dx%d tables (%zu mip levels) in %.1f ms; wrote %s\n", w, h, luts.levels.size(), ms, out->c_str());
    if (plot) {
        char caption[256];
        std::snprintf(caption, sizeof caption, "n = %.3g, %s", params.ior, illuminant.c_str());
        writeFilmPlot(*plot, luts, caption);
        std::printf("wrote %s\n", plot->c_str());
    }
    return kExitOk;
}

} // namespace

int runFilm(const Arguments& arguments) {
    if (arguments.empty() || arguments[0] == "--help" || arguments[0] == "-h") {
        std::fputs(helpText(kFilmSpec).c_str(), arguments.empty() ? stderr : stdout);
        return arguments.empty() ? kExitUsage : kExitOk;
    }
    const Arguments rest(arguments.begin() + 1, arguments.end());
    if (arguments[0] == "reflectance") return runReflectance(rest);
    if (arguments[0] == "rgb") return runRgb(rest);
    if (arguments[0] == "lut") return runLut(rest);
    throw UsageError("unknown film command '" + arguments[0] + "' (reflectance, rgb or lut)");
}

} // namespace bubble
