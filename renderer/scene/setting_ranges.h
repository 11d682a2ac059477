#pragma once
// One checked range per setting, shared by the command-line flags and the scene file's
// extras.bubble keys: a value is refused the same way wherever it comes from, before any work.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bubble {

struct SettingRange {
    const char* key;  // extras.bubble key; the flag is "--" + key with '_' as '-'
    double min, max;
    bool whole;       // an integer
    const char* unit;
};

inline constexpr SettingRange kSettingRanges[] = {
    {"resolution", 16, 512, true, "cells per patch side"},
    {"metres_per_unit", 1e-4, 100, false, "m"},
    {"surfactant", 1e-9, 1e-4, false, "mol/m^2"},
    {"temperature", 273.15, 373.15, false, "K"},
    {"viscosity", 0, 1e-2, false, "m^2/s"},
    {"gravity", 0, 100, false, "m/s^2"},
    {"air_friction", 1e-3, 10, false, "kg/(m^2 s)"}, // none at all: a vanishing film would have no bound on its speed
    {"air_flow", 0, 2, false, "m/s"},
    {"air_scale", 1e-3, 10, false, "m"},
    {"evaporation", 0, 1e4, false, "nm/s"},
    {"rupture_nm", 0, 1000, false, "nm"},
    {"drainage", 0, 10, false, "scene units/s"},
    {"buoyancy", 0, 10, false, "per unit relative thickness excess"},
    {"dt", 1e-5, 0.1, false, "s"},
    {"seed", 0, 9e15, true, ""},
    {"exposure", 1e-3, 1e3, false, ""},
    {"thickness_min_nm", 0, 1e5, false, "nm"},
    {"thickness_max_nm", 0, 1e5, false, "nm"},
    {"residual", 1e-8, 0.5, false, "relative"},
    {"orbit", -36000, 36000, false, "degrees"},
    {"burst_time", 0, 1e6, false, "s"},
    {"fps", 0.01, 10000, false, "frames per simulated second"},
    {"fov", 1, 170, false, "degrees"},
    {"environment_rotation", -36000, 36000, false, "degrees"},
    {"environment_intensity", 0, 1e6, false, ""},
    {"camera", -1e6, 1e6, false, "scene units"}, // each coordinate of --camera-position and --camera-target
    {"burst_slowdown", 1, 1e6, false, "times slower than real time"},
    {"burst_at", -1e6, 1e6, false, "scene units"}, // each coordinate
    // The shape's own dynamics: a start squashed along y at equal volume, a push along the normal.
    {"squash", 0.7, 1.4, false, "times the round bubble's height"}, // where the cage holds the volume to about 1%
    {"poke_at", -1e6, 1e6, false, "scene units"}, // each coordinate of --poke's point
    {"poke_speed", -10, 10, false, "m/s"},
};

// A setting's flag: "--" + key with '_' as '-' ("thickness_min_nm": "--thickness-min-nm").
inline std::string settingFlag(std::string_view key) {
    std::string flag = "--" + std::string(key);
    for (char& c : flag)
        if (c == '_') c = '-';
    return flag;
}

inline const SettingRange& settingRange(std::string_view key) {
    for (const auto& r : kSettingRanges)
        if (key == r.key) return r;
    throw std::logic_error("no range for setting " + std::string(key));
}

// The shortest of %g's forms that reads back as `x`: 0.10000001 is not shown as the bound 0.1.
inline std::string settingNumber(double x) {
    char text[32];
    for (int digits = 6; digits <= 17; ++digits) {
        std::snprintf(text, sizeof text, "%.*g", digits, x);
        if (std::strtod(text, nullptr) == x) break;
    }
    return text;
}

// Empty when `value` is acceptable, else what is wrong with it ("1e+30 is outside [...]").
inline std::string settingProblem(const SettingRange& r, double value) {
    if (!(value >= r.min && value <= r.max))
        return settingNumber(value) + " is outside [" + settingNumber(r.min) + ", " + settingNumber(r.max) + "]" +
               (*r.unit ? std::string(" ") + r.unit : "");
    if (r.whole && value != std::floor(value)) return settingNumber(value) + " is not a whole number";
    if (std::string_view(r.key) == "resolution" && std::fmod(value, 2.0) != 0) return settingNumber(value) + " is not even";
    return {};
}

} // namespace bubble
