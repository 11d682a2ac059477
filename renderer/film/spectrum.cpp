#include "film/spectrum.h"

#include "base/input_file.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#ifndef BUBBLE_COLORD_DIR
#define BUBBLE_COLORD_DIR "/usr/share/colord"
#endif

namespace bubble {

namespace {

bool parseDouble(const std::string& text, double& value) {
    if (text.empty()) return false;
    char* end = nullptr;
    errno = 0;
    value = std::strtod(text.c_str(), &end);
    return *end == '\0' && errno != ERANGE && std::isfinite(value);
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\"");
    const auto e = s.find_last_not_of(" \t\r\"");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Under base/input_file.h's rule: spectral tables are text of a few kilobytes.
std::string readSpectralFile(const std::string& path, const std::string& what) {
    constexpr uint64_t kMaxSpectralFileBytes = uint64_t(16) << 20;
    std::string bytes;
    if (const std::string problem = readInputFile(path, what, kMaxSpectralFileBytes, bytes); !problem.empty())
        throw SpectralDataError(path + ": " + problem);
    return bytes;
}

std::string upper(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
    return s;
}

} // namespace

SampledSpectra readCgats(const std::string& path) {
    std::istringstream in(readSpectralFile(path, "a CGATS spectral data file"));
    std::map<std::string, std::string> keywords;
    SampledSpectra out;
    std::string line;
    int line_number = 0;
    bool in_data = false, in_format = false;
    size_t bands = 0;
    while (std::getline(in, line)) {
        ++line_number;
        std::istringstream words(line);
        std::string first;
        if (!(words >> first)) continue;
        if (first == "BEGIN_DATA_FORMAT") { in_format = true; continue; }
        if (first == "END_DATA_FORMAT") { in_format = false; continue; }
        if (first == "BEGIN_DATA") { in_data = true; continue; }
        if (first == "END_DATA") { in_data = false; continue; }
        if (in_format) {
            std::string field = first;
            do {
                if (field.rfind("SPEC_", 0) != 0)
                    throw SpectralDataError(path + ":" + std::to_string(line_number) + ": unexpected field '" + field + "'");
                double nm;
                if (!parseDouble(field.substr(5), nm))
                    throw SpectralDataError(path + ":" + std::to_string(line_number) + ": bad wavelength field '" + field + "'");
                out.wavelengths_nm.push_back(nm);
            } while (words >> field);
            bands = out.wavelengths_nm.size();
            continue;
        }
        if (in_data) {
            std::vector<double> values;
            std::string word = first;
            do {
                double v;
                if (!parseDouble(word, v))
                    throw SpectralDataError(path + ":" + std::to_string(line_number) + ": '" + word + "' is not a number");
                values.push_back(v);
            } while (words >> word);
            if (values.size() != bands)
                throw SpectralDataError(path + ":" + std::to_string(line_number) + ": " + std::to_string(values.size()) +
                                        " values for " + std::to_string(bands) + " bands");
            out.sets.push_back(std::move(values));
            continue;
        }
        std::string rest;
        std::getline(words, rest);
        keywords[first] = rest;
    }
    if (out.sets.empty() || bands < 2) throw SpectralDataError(path + ": no spectral data found");
    // The header's SPECTRAL_START_NM / SPECTRAL_END_NM are authoritative: some colord files name
    // their fields in other units (CIE-A.sp says SPEC_300000 for 300 nm).
    double start = 0, end = 0;
    if (keywords.count("SPECTRAL_START_NM") && keywords.count("SPECTRAL_END_NM") &&
        parseDouble(trim(keywords["SPECTRAL_START_NM"]), start) && parseDouble(trim(keywords["SPECTRAL_END_NM"]), end)) {
        if (!(end > start)) throw SpectralDataError(path + ": SPECTRAL_END_NM is not above SPECTRAL_START_NM");
        for (size_t i = 0; i < bands; ++i) out.wavelengths_nm[i] = start + (end - start) * double(i) / double(bands - 1);
    }
    for (size_t i = 1; i < bands; ++i)
        if (!(out.wavelengths_nm[i] > out.wavelengths_nm[i - 1]))
            throw SpectralDataError(path + ": wavelengths are not increasing");
    return out;
}

SampledSpectra readTwoColumnSpd(const std::string& path) {
    std::istringstream in(readSpectralFile(path, "an SPD file"));
    SampledSpectra out;
    out.sets.resize(1);
    std::string line;
    int line_number = 0;
    while (std::getline(in, line)) {
        ++line_number;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::replace(line.begin(), line.end(), ',', ' ');
        std::replace(line.begin(), line.end(), '\t', ' ');
        std::istringstream words(line);
        std::vector<std::string> fields;
        for (std::string w; words >> w;) fields.push_back(w);
        if (fields.empty()) continue;
        const std::string where = path + ":" + std::to_string(line_number) + ": ";
        if (fields.size() != 2) throw SpectralDataError(where + "expected two columns (nm power), found " + std::to_string(fields.size()));
        double nm, power;
        if (!parseDouble(fields[0], nm)) throw SpectralDataError(where + "wavelength '" + fields[0] + "' is not a number");
        if (!parseDouble(fields[1], power)) throw SpectralDataError(where + "power '" + fields[1] + "' is not a number");
        if (power < 0) throw SpectralDataError(where + "negative power " + fields[1]);
        if (!out.wavelengths_nm.empty() && !(nm > out.wavelengths_nm.back()))
            throw SpectralDataError(where + "wavelengths must increase (" + fields[0] + " after " +
                                    std::to_string(out.wavelengths_nm.back()) + ")");
        out.wavelengths_nm.push_back(nm);
        out.sets[0].push_back(power);
    }
    if (out.wavelengths_nm.size() < 2) throw SpectralDataError(path + ": needs at least two samples");
    return out;
}

Spectrum resample(const SampledSpectra& data, size_t set, const std::string& what) {
    const auto& wl = data.wavelengths_nm;
    const auto& v = data.sets.at(set);
    if (wl.front() > kLambdaMinNm || wl.back() < kLambdaMaxNm)
        throw SpectralDataError(what + ": covers " + std::to_string(int(wl.front())) + "-" + std::to_string(int(wl.back())) +
                                " nm; bubble needs " + std::to_string(kLambdaMinNm) + "-" + std::to_string(kLambdaMaxNm) + " nm");
    Spectrum out{};
    size_t j = 0;
    for (int i = 0; i < kSpectrumSamples; ++i) {
        const double nm = wavelengthNm(i);
        while (j + 2 < wl.size() && wl[j + 1] < nm) ++j;
        const double t = std::clamp((nm - wl[j]) / (wl[j + 1] - wl[j]), 0.0, 1.0);
        out[i] = v[j] + t * (v[j + 1] - v[j]);
    }
    return out;
}

std::string colordDirectory() {
    if (const char* env = std::getenv("BUBBLE_COLORD_DIR"); env && *env) return env;
    return BUBBLE_COLORD_DIR;
}

ColourMatchingFunctions loadColourMatchingFunctions(Observer observer) {
    const std::string path = colordDirectory() + (observer == Observer::Cie1931_2deg ? "/cmf/CIE1931-2deg-XYZ.cmf"
                                                                                      : "/cmf/CIE1964-10deg-XYZ.cmf");
    if (!std::filesystem::exists(path))
        throw SpectralDataError(path + ": CIE colour matching functions not found (Debian package colord-data)");
    const SampledSpectra data = readCgats(path);
    if (data.sets.size() != 3) throw SpectralDataError(path + ": expected 3 data sets (x, y, z)");
    return {resample(data, 0, path), resample(data, 1, path), resample(data, 2, path)};
}

std::vector<std::string> availableIlluminants() {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(colordDirectory() + "/illuminant", ec)) {
        const std::string file = entry.path().filename().string();
        if (file.rfind("CIE-", 0) == 0 && entry.path().extension() == ".sp")
            names.push_back(file.substr(4, file.size() - 7));
    }
    std::sort(names.begin(), names.end());
    return names;
}

Spectrum loadIlluminant(const std::string& name_or_path) {
    const std::string cie = colordDirectory() + "/illuminant/CIE-" + upper(name_or_path) + ".sp";
    const bool looks_like_path = name_or_path.find('/') != std::string::npos || name_or_path.find('.') != std::string::npos;
    if (!looks_like_path && std::filesystem::exists(cie)) {
        const SampledSpectra data = readCgats(cie);
        return resample(data, 0, cie);
    }
    if (std::filesystem::exists(name_or_path)) return resample(readTwoColumnSpd(name_or_path), 0, name_or_path);
    if (!looks_like_path && !std::filesystem::is_directory(colordDirectory() + "/illuminant"))
        throw SpectralDataError(colordDirectory() + "/illuminant: the CIE data folder does not exist, so illuminant '" +
                                name_or_path + "' cannot be read (Debian package colord-data, or set BUBBLE_COLORD_DIR)");
    std::string known;
    for (const auto& n : availableIlluminants()) known += (known.empty() ? "" : ", ") + n;
    throw SpectralDataError("unknown illuminant '" + name_or_path + "': not one of " +
                            (known.empty() ? std::string("(none found; install colord-data)") : known) +
                            ", and no such SPD file");
}

} // namespace bubble
