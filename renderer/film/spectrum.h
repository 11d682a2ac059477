#pragma once
// Spectra on bubble's integration grid, 1 nm steps over 380-780 nm, and the data they come
// from: CIE colour matching functions and illuminants as Debian's colord-data ships them
// (CGATS text under /usr/share/colord/), or a user's two-column SPD file.
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace bubble {

inline constexpr int kLambdaMinNm = 380;
inline constexpr int kLambdaMaxNm = 780;
inline constexpr int kSpectrumSamples = kLambdaMaxNm - kLambdaMinNm + 1; // 401, 1 nm apart

using Spectrum = std::array<double, kSpectrumSamples>;

inline double wavelengthNm(int i) { return kLambdaMinNm + i; }

// Bad or missing spectral data: names the file, and the line where it applies.
class SpectralDataError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Tabulated data as read: evenly or unevenly spaced samples, one or more sets.
struct SampledSpectra {
    std::vector<double> wavelengths_nm;         // increasing
    std::vector<std::vector<double>> sets;      // each the same length as wavelengths_nm
};

// Reads a colord CGATS file (.cmf with three sets, .sp with one).
SampledSpectra readCgats(const std::string& path);
// Reads a user SPD: lines of "nm power" (whitespace or comma separated, '#' comments).
SampledSpectra readTwoColumnSpd(const std::string& path);
// Linear interpolation onto the 1 nm grid; the data must cover 380-780 nm.
Spectrum resample(const SampledSpectra& data, size_t set, const std::string& what);

enum class Observer { Cie1931_2deg, Cie1964_10deg };

struct ColourMatchingFunctions {
    Spectrum x, y, z;
};

std::string colordDirectory(); // $BUBBLE_COLORD_DIR, else the build-time path
ColourMatchingFunctions loadColourMatchingFunctions(Observer observer = Observer::Cie1931_2deg);

// `name_or_path`: a CIE illuminant colord ships (D65, D50, A, F2, ..., case-insensitive) or
// the path of a two-column SPD file. Throws SpectralDataError naming what was tried.
Spectrum loadIlluminant(const std::string& name_or_path);
std::vector<std::string> availableIlluminants();

} // namespace bubble
