#include "fluid/step_plan.h"

#include "fluid/cpu_solver.h"
#include "fluid/state_fields.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bubble {

using namespace bubble::gpu;

double chebyshevErrorBound(double rho, int sweeps) {
    const double r = rho / (1.0 + std::sqrt(1.0 - rho * rho));
    return 2.0 * std::pow(r, sweeps) / (1.0 + std::pow(r, 2 * sweeps));
}

int chebyshevSweeps(double rho, double tolerance, int max_sweeps) {
    int sweeps = 1;
    while (sweeps < max_sweeps && chebyshevErrorBound(rho, sweeps) > tolerance) ++sweeps;
    return sweeps;
}

double chebyshevWeight(double rho, uint32_t k, double previous) {
    if (k <= 1) return 1.0;
    if (k == 2) return 2.0 / (2.0 - rho * rho);
    return 1.0 / (1.0 - 0.25 * rho * rho * previous);
}

namespace {
constexpr int kAirOctaves = 4;
static_assert(BUBBLE_AIR_WAVES % kAirOctaves == 0);
} // namespace

std::array<AirWave, BUBBLE_AIR_WAVES> airWaves(const FluidParams& params) {
    std::array<AirWave, BUBBLE_AIR_WAVES> waves{};
    uint64_t state = params.seed * 0x9E3779B97F4A7C15ull + 0xA17F10Eull; // SplitMix64 from the seed
    auto random = [&] {
        state += 0x9E3779B97F4A7C15ull;
        uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return double((z ^ (z >> 31)) >> 11) / double(1ull << 53);
    };
    // Room air carries a spectrum of eddies: octaves a factor of two apart from air_scale down,
    // each of BUBBLE_AIR_WAVES / kAirOctaves waves. Kolmogorov's inertial range gives an eddy of
    // size L the speed ~ L^(1/3), and each drifts at its own rate ~ speed / L, so the small ones
    // strain the film fastest. The octaves' speeds add up to an RMS of air_flow.
    const double s = params.metres_per_unit;
    constexpr int per_octave = BUBBLE_AIR_WAVES / kAirOctaves;
    double weights = 0;
    for (int o = 0; o < kAirOctaves; ++o) weights += std::pow(2.0, -2.0 * o / 3.0);
    for (int k = 0; k < BUBBLE_AIR_WAVES; ++k) {
        AirWave& w = waves[size_t(k)];
        const int octave = k / per_octave;
        const double size = params.air_scale * std::pow(0.5, octave); // m
        const double speed = params.air_flow * std::sqrt(std::pow(2.0, -2.0 * octave / 3.0) / weights);
        // Each wave's RMS speed along the surface is its amplitude / sqrt(3): amplitude sqrt(3 / n) an octave.
        const double amplitude = speed / s * std::sqrt(3.0 / per_octave);
        const double z = 2.0 * random() - 1.0, azimuth = 2.0 * M_PI * random(), r = std::sqrt(std::max(1.0 - z * z, 0.0));
        const double wavenumber = 2.0 * M_PI * s / size * (0.75 + 0.5 * random());
        const double omega = speed / size * (0.5 + random());
        w.wave = vec4(float(r * std::cos(azimuth) * wavenumber), float(r * std::sin(azimuth) * wavenumber), float(z * wavenumber),
                      float(2.0 * M_PI * random()));
        w.rate = vec4(float(omega), float(amplitude / wavenumber), 0.0f, 0.0f);
    }
    return waves;
}

uint32_t forcesMode(const FluidParams& params) { return params.model == FilmModel::Stam ? 1u : 2u; }

namespace {

// The weights need a radius under 1. Past 0.99 (stiff settings, where the sweep cap meets no
// tolerance anyway) they take 0.99, which still damps every mode.
constexpr double kMaxDiffusionRadius = 0.99;

double diffusionKappaDt(const FluidParams& params) {
    return std::max(sceneViscosity(params), sceneThicknessDiffusion(params)) * params.dt;
}

} // namespace

// Measured on the rung of kappa dt at or above it (eight a factor of two): a larger kappa dt
// has the larger radius, so the rung's bounds it, and a slider's drag measures a few rungs,
// not one radius a frame.
double diffusionRadius(const FluidGrid& grid, const FluidParams& params) {
    const double kappa = diffusionKappaDt(params);
    if (kappa <= 0) return 0.0;
    const int rung = int(std::ceil(8.0 * std::log2(kappa)));
    std::lock_guard<std::mutex> lock(grid.diffusion_radii->mutex);
    auto [it, added] = grid.diffusion_radii->by_rung.try_emplace(rung, 0.0);
    const double rung_kappa = std::exp2(rung / 8.0);
    if (added)
        it->second = std::min(kMaxDiffusionRadius, grid.moving ? diffusionSweepRadiusBound(grid, rung_kappa)
                                                               : diffusionSweepRadius(grid, rung_kappa, kMaxDiffusionRadius));
    return it->second;
}

// The first guess (x = b) is off by the diffusion's own change; the sweeps stop once
// `diffusion_tolerance` of it is left, or at the cap. The radius is measured: Gershgorin's
// bound, which the stiffest cells set, is past 1 on the 54-patch bubble at 32, where the
// sweep's own radius is 0.969.
std::vector<float> diffusionWeights(const FluidGrid& grid, const FluidParams& params) {
    if (diffusionKappaDt(params) <= 0 || params.max_diffusion_sweeps <= 0) return {};
    const double rho = diffusionRadius(grid, params);
    const int sweeps = chebyshevSweeps(rho, params.diffusion_tolerance, params.max_diffusion_sweeps);
    std::vector<float> weights;
    double w = 1.0;
    for (int k = 1; k <= sweeps; ++k) {
        w = chebyshevWeight(rho, uint32_t(k), w);
        weights.push_back(float(w));
    }
    return weights;
}

PassCoefficients passCoefficients(const FluidGrid& grid, const FluidParams& params, const FluidState& state,
                                  const StepInput& input) {
    PassCoefficients c;
    c.diffusion_weights = diffusionWeights(grid, params);
    FluidPush& p = c.push;
    const double s = params.metres_per_unit, gravity = modelGravity(params) / s; // scene units / s^2
    const bool stam = params.model == FilmModel::Stam;
    p.gravity = vec4(glm::vec3(grid.gravity_direction), float(gravity));
    p.n = grid.n;
    p.patches = grid.patches;
    p.dt = float(params.dt);
    p.time = float(state.time);
    p.mode = forcesMode(params); // the advection's, which the CPU reference reads
    const double h_mean = grid.area > 0 ? state.volumeTarget() / grid.area : 0.0;
    p.h_reference = (params.seed_faithful || !stam) ? 0.0f : float(h_mean);
    p.buoyancy = (params.seed_faithful || !stam) ? 0.0f : float(params.buoyancy);
    FilmConstants& f = c.film;
    f.model = stam ? kModelStam : kModelChemomechanical;
    f.dt = float(params.dt);
    f.gravity = float(gravity);
    const double rt = kGasConstant * params.temperature;
    f.marangoni = float(2.0 * rt * params.dt / (kLiquidDensity * s * s * 1e-9));
    f.friction_nm = float(params.dt * airFriction(params, grid.extent * s) / kLiquidDensity * 1e9);
    f.air_speed = float(params.air_flow / s);
    c.air = airWaves(params);
    f.surfactant_floor = float(params.surfactant * 1e-6);
    c.planes = statePlaneCoefficients(params);
    if (input.splats.size() > BUBBLE_FLUID_MAX_SPLATS) // the push constants hold this many
        throw std::invalid_argument("a flow step takes at most " + std::to_string(BUBBLE_FLUID_MAX_SPLATS) +
                                    " force splats, got " + std::to_string(input.splats.size()));
    p.splat_count = uint(input.splats.size());
    for (uint k = 0; k < p.splat_count; ++k) {
        p.splat_pos[k] = vec4(input.splats[k].position, input.splats[k].radius);
        p.splat_force[k] = vec4(input.splats[k].force, float(input.splats[k].film + 1));
    }
    // Flux = kappa h^3 (gravity . tangent): scaled so the mean film drains at `drainage`.
    c.drain_kappa = (params.seed_faithful || !stam || h_mean <= 0)
                        ? 0.0f
                        : float(params.drainage * gravity / (h_mean * h_mean));
    return c;
}

gpu::MultigridPush multigridPush(const FluidGrid& grid, const FluidParams& params, int level, uint32_t kind) {
    // A level of the patches (n, base, ghost entries), or an aggregate level (n 0, its rows as
    // `patches`, its number among the aggregates as `ghost_first`).
    auto layout = [&](int l, gpu::MultigridPush& m) {
        if (size_t(l) < grid.levels.size()) {
            const GridLevel& g = grid.levels.at(size_t(l));
            m.n = g.n;
            m.patches = grid.patches;
            m.base = g.base;
            m.ghost_first = g.ghost_first;
        } else {
            const FluidGrid::AggregateLevel& a = grid.aggregate_levels.at(size_t(l) - grid.levels.size());
            m.n = 0;
            m.patches = a.rows;
            m.base = a.base;
            m.ghost_first = uint32_t(size_t(l) - grid.levels.size());
        }
    };
    gpu::MultigridPush m{};
    layout(level, m);
    m.level = uint32_t(level);
    if (kind != kMultigridSmooth) { // the finer level restricts, the coarser prolongs
        gpu::MultigridPush other{};
        layout(kind == kMultigridRestrict ? level - 1 : level + 1, other);
        m.other_n = other.n;
        m.other_base = other.base;
    }
    m.omega = float(params.smoother_weight);
    return m;
}

} // namespace bubble
