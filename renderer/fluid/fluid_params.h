#pragma once
// Everything that sets up and drives the surface flow. The physical settings are in SI units
// (docs: film-physics.md); the solver works in scene units (metres_per_unit converts), seconds
// and nanometres of thickness.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace bubble {

enum class FilmModel {
    Chemomechanical, // a compressible film held up by its surfactant (Marangoni), air drag and flow
    Stam,            // incompressible flow with ad hoc drainage and buoyancy (the seed's, extended)
};
inline const char* filmModelName(FilmModel model) { return model == FilmModel::Stam ? "stam" : "chemomechanical"; }

// What one film of a scene (a mesh node, docs/scene-format.md) sets apart from the scene's
// settings: it covers the grid's patches from first_patch to the next film's first.
struct FilmOverrides {
    uint32_t first_patch = 0;
    std::optional<double> thickness_min_nm, thickness_max_nm, surfactant, evaporation;
};
// A film's physics resolved over the scene's.
struct FilmPhysics {
    uint32_t first_patch = 0, patch_end = 0;
    double thickness_min_nm = 0, thickness_max_nm = 0, surfactant = 0, evaporation = 0;
};

struct FluidParams {
    FilmModel model = FilmModel::Chemomechanical;
    uint32_t resolution = 64;   // cells per patch side (even)
    double dt = 1.0 / 60.0;     // s
    double metres_per_unit = 0.05; // the default bubble (radius 1) is 5 cm
    // < 0 below: the model's default (modelViscosity, modelGravity, airFriction).
    double viscosity = -1;      // kinematic, m^2/s (implicit)
    double gravity = -1;        // m/s^2, along the scene's -y
    double temperature = 298.15;  // K
    double surfactant = 1e-6;   // mean surface concentration G0, mol/m^2
    // Initially G0 everywhere (a surface saturated from a solution above the CMC: thickness
    // differences carry no Marangoni force at the start), else G0 h / h_mean (G / h uniform).
    bool uniform_surfactant = true;
    double air_friction = -1;   // kg/(m^2 s), per unit area of film and unit velocity against the air
    double air_flow = 0.03;     // RMS speed of the ambient air flow, m/s (0: none)
    double air_scale = 0.03;    // its largest eddies' size, m (smaller ones follow: step_plan.cpp airWaves)
    double evaporation = 0.0;   // nm/s
    double rupture_nm = 10.0;   // the film ruptures below this thickness (0: never)
    double thickness_min_nm = 200.0; // initial thickness range
    double thickness_max_nm = 900.0;
    uint64_t seed = 1;
    // Stam's model only, in scene units.
    double buoyancy = 0.5;      // force per unit relative thickness excess, per unit gravity
    double drainage = 0.02;     // h^3 lubrication flux scale, scene units / s at the mean thickness
    bool seed_faithful = false; // thickness as a passive density: no drainage, no buoyancy
    // The solver.
    // m^2/s, of thickness and surfactant alike: a surfactant's molecular surface diffusivity.
    double thickness_diffusion = 1e-9;
    int max_diffusion_sweeps = 12;     // sweeps of the implicit diffusion, at most
    // Their error bound on the slowest mode, relative to the diffusion's change (docs/architecture.md: why 0.35).
    double diffusion_tolerance = 0.35;
    double residual = 1e-3;     // relative residual of the pressure (or surfactant) solve
    int max_pressure_cycles = 20;       // multigrid V-cycles per step, at most
    double smoother_weight = 0.8;       // damped Jacobi in the V-cycle
    bool maccormack = true;     // MacCormack advection with a limiter (else semi-Lagrangian): sharper bands
    // The scene's films in patch order, each with its own volume and surfactant kept; empty: one
    // film over every patch.
    std::vector<FilmOverrides> films;
};

// The films of a grid of `patches` patches, at least one.
inline std::vector<FilmPhysics> filmPhysics(const FluidParams& params, uint32_t patches) {
    const std::vector<FilmOverrides> films = params.films.empty() ? std::vector<FilmOverrides>(1) : params.films;
    std::vector<FilmPhysics> out;
    for (size_t f = 0; f < films.size(); ++f) {
        const FilmOverrides& o = films[f];
        out.push_back({o.first_patch, f + 1 < films.size() ? films[f + 1].first_patch : patches,
                       o.thickness_min_nm.value_or(params.thickness_min_nm), o.thickness_max_nm.value_or(params.thickness_max_nm),
                       o.surfactant.value_or(params.surfactant), o.evaporation.value_or(params.evaporation)});
    }
    return out;
}
// Film index of every patch.
inline std::vector<uint32_t> filmOfPatch(const FluidParams& params, uint32_t patches) {
    std::vector<uint32_t> film(patches, 0);
    const std::vector<FilmPhysics> films = filmPhysics(params, patches);
    for (uint32_t f = 0; f < films.size(); ++f)
        for (uint32_t p = films[f].first_patch; p < films[f].patch_end && p < patches; ++p) film[p] = f;
    return film;
}
inline bool anyEvaporation(const FluidParams& params) {
    if (params.evaporation > 0) return true;
    for (const FilmOverrides& f : params.films)
        if (f.evaporation.value_or(0.0) > 0) return true;
    return false;
}

// Physical constants of the film (film-physics.md section 1).
inline constexpr double kLiquidDensity = 1000.0;     // kg/m^3
inline constexpr double kGasConstant = 8.314;        // J/(mol K)
inline constexpr double kAirDensity = 1.184;         // kg/m^3
inline constexpr double kAirViscosity = 1.562e-5;    // m^2/s
inline constexpr double kWaterSurfaceTension = 0.0728; // N/m

// The settings a negative value leaves to the model: the chemomechanical film's viscosity is
// the effective one of film-physics.md, gravity the Earth's; Stam's model keeps the values it
// was tuned with (2e-4 scene units^2/s and 1 scene unit/s^2 at 5 cm a unit).
inline double modelViscosity(const FluidParams& params) { // m^2/s
    if (params.viscosity >= 0) return params.viscosity;
    return params.model == FilmModel::Stam ? 2e-4 * 0.05 * 0.05 : 1e-4;
}
inline double modelGravity(const FluidParams& params) { // m/s^2
    if (params.gravity >= 0) return params.gravity;
    return params.model == FilmModel::Stam ? 0.05 : 9.81;
}
// Air friction: the setting, or 2 rho_air sqrt(nu_air U / L) with U = 1 m/s and L the bubble's
// size in metres (a laminar boundary layer).
inline double airFriction(const FluidParams& params, double bubble_size_m) {
    if (params.air_friction >= 0) return params.air_friction;
    return 2.0 * kAirDensity * std::sqrt(kAirViscosity * 1.0 / std::max(bubble_size_m, 1e-6));
}
// The viscosity and the thickness's diffusivity in scene units^2/s.
inline double sceneViscosity(const FluidParams& params) {
    return modelViscosity(params) / (params.metres_per_unit * params.metres_per_unit);
}
inline double sceneThicknessDiffusion(const FluidParams& params) {
    return params.thickness_diffusion / (params.metres_per_unit * params.metres_per_unit);
}

} // namespace bubble
