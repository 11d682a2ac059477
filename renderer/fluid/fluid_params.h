#pragma once
// Everything that sets up and drives the surface flow. Units: lengths in scene units, time in
// seconds, thickness in nanometres.
#include <cstdint>

namespace bubble {

struct FluidParams {
    uint32_t resolution = 64;   // cells per patch side (even)
    double dt = 1.0 / 60.0;
    double viscosity = 2e-4;    // kinematic, scene units^2 / s (implicit)
    double thickness_diffusion = 1e-4; // scene units^2 / s
    int max_diffusion_sweeps = 12;     // sweeps of the implicit diffusion, at most
    double diffusion_tolerance = 1e-3; // their error bound, relative to the diffusion's change
    double gravity = 1.0;       // scene units / s^2, along -y
    double buoyancy = 0.5;      // force per unit relative thickness excess, per unit gravity
    double drainage = 0.02;     // h^3 lubrication flux scale, scene units / s at the mean thickness
    double evaporation = 0.0;   // nm / s
    double residual = 1e-3;     // relative residual of the pressure solve
    int max_pressure_cycles = 20;       // multigrid V-cycles per step, at most
    double smoother_weight = 0.8;       // damped Jacobi in the V-cycle
    double surfactant = 1e-6;   // mean surface concentration G0, mol/m^2 (initially G0 h / h_mean)
    double thickness_min_nm = 200.0; // initial thickness range
    double thickness_max_nm = 900.0;
    uint64_t seed = 1;
    bool seed_faithful = false; // thickness as a passive density: no drainage, no buoyancy
    bool maccormack = false;    // MacCormack advection with a limiter: sharper bands
};

} // namespace bubble
