#include "fluid/fluid_state.h"

#include "fluid/state_fields.h"

#include "base/atomic_file.h"
#include "base/input_file.h"
#include "scene/input_error.h"
#include "scene/scene_settings.h"
#include "scene/setting_ranges.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <string_view>
#include <cstring>

namespace bubble {

namespace {

uint64_t mix64(uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    return x ^ (x >> 33);
}

double lattice(int64_t x, int64_t y, int64_t z, uint64_t seed) {
    const uint64_t h = mix64(uint64_t(x) * 0x9E3779B97F4A7C15ull ^ mix64(uint64_t(y) + 0x632BE59BD9B4E019ull) ^
                             mix64(uint64_t(z) * 0x85EBCA77C2B2AE63ull + seed));
    return double(h >> 11) / double(1ull << 53);
}

// The finest scale of a freshly blown film's thickness variation (film-physics.md section 6).
constexpr double kFinestInitialThicknessM = 2e-3;

// Smooth value noise in [0, 1] over world position.
double valueNoise(glm::dvec3 p, uint64_t seed) {
    const glm::dvec3 f = glm::floor(p);
    const glm::dvec3 t = p - f;
    const glm::dvec3 s = t * t * (3.0 - 2.0 * t);
    double result = 0;
    for (int k = 0; k < 8; ++k) {
        const int dx = k & 1, dy = (k >> 1) & 1, dz = (k >> 2) & 1;
        const double w = (dx ? s.x : 1 - s.x) * (dy ? s.y : 1 - s.y) * (dz ? s.z : 1 - s.z);
        result += w * lattice(int64_t(f.x) + dx, int64_t(f.y) + dy, int64_t(f.z) + dz, seed);
    }
    return result;
}

constexpr char kMagic[8] = {'B', 'U', 'B', 'F', 'L', 'O', 'W', '\0'};
// 3: whole-file checksum, geometry fingerprint, physics settings; 4: the field table's planes;
// 5: the chemomechanical film's settings and the model; 6: the film's cell coefficients of the
// coarser multigrid levels; 7: the shot's timing
constexpr uint32_t kVersion = 9; // 9: the bubble's own shape, the animation played

uint64_t checksum(const void* data, size_t bytes, uint64_t h = 1469598103934665603ull) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull; // FNV-1a
    return h;
}

// The physics settings a checkpoint records: every row of the settings table
// (scene/scene_settings.h), then the thickness diffusion, which has no flag.
constexpr size_t kPhysicsCount = std::size(kPhysicsSettings) + 1;
double FluidParams::*physicsMember(size_t k) {
    return k < std::size(kPhysicsSettings) ? kPhysicsSettings[k].member : &FluidParams::thickness_diffusion;
}
std::string physicsName(size_t k) {
    return k < std::size(kPhysicsSettings) ? settingFlag(kPhysicsSettings[k].key) : std::string("the thickness diffusion");
}

struct Header {
    char magic[8];
    uint32_t version, patches, resolution, flags; // flags: 1 seed-faithful, 2 MacCormack, 4 Stam's model
    uint64_t seed, steps;
    double time, volume_target, film_area;
    uint64_t geometry_fingerprint;
    uint64_t field_table; // fieldTableFingerprint: which fields the state planes hold
    double physics[kPhysicsCount];
    double surfactant_target;
    uint64_t cell_count, pressure_count, coefficient_count; // coefficient_count: 0 or the coarser levels' cells
    uint64_t file_checksum; // FNV-1a of the whole file with this field zero
    uint64_t shot_recorded; // 1: a shot's frame, with its timing (ShotTiming) below
    uint64_t shot_steps_per_frame, shot_prewarm, shot_first_number;
    uint64_t film_count; // the films' (volume, surfactant) targets, doubles, follow the payload's arrays
    uint64_t shape_count; // then the bubble's own shape, doubles (FluidState::shape)
    uint64_t animation;   // CheckpointInfo::animation
};

// The field table's layout (names and components, state_fields.h): a state written with another
// table cannot be read as this one.
uint64_t fieldTableFingerprint() {
    uint64_t h = 1469598103934665603ull;
    for (const StateField& f : kStateFields) {
        h = checksum(f.name, std::strlen(f.name), h);
        const uint32_t where[2] = {f.component, f.count};
        h = checksum(where, sizeof where, h);
    }
    return h;
}

uint32_t physicsFlags(const FluidParams& p) {
    return (p.seed_faithful ? 1u : 0u) | (p.maccormack ? 2u : 0u) | (p.model == FilmModel::Stam ? 4u : 0u);
}

std::string number(double x) {
    char text[64];
    std::snprintf(text, sizeof text, "%.9g", x);
    return text;
}

uint64_t fileChecksum(Header header, std::string_view payload) {
    header.file_checksum = 0;
    return checksum(payload.data(), payload.size(), checksum(&header, sizeof header));
}

} // namespace

FluidState initialFluidState(const FluidGrid& grid, const FluidParams& params) {
    FluidState s;
    s.cells.assign(stateSize(grid), glm::vec4(0.0f));
    s.pressure.assign(grid.cellCount(), 0.0f);
    s.pressure_previous = s.pressure;
    // A freshly blown film varies on every scale, from the bubble's size down to millimetres, and
    // its liquid has begun to gather at the bottom (film-physics.md section 6): octaves of noise a
    // factor of two apart whose amplitudes follow the Obukhov-Corrsin spectrum of a scalar stirred
    // by turbulent air (differences over a distance r grow as r^(1/3)), the finest at 2 mm or
    // three cells, whichever the grid resolves, over a trend thicker towards the bottom; the
    // result is stretched onto the thickness range.
    const double s_m = params.metres_per_unit;
    const double largest = std::max(grid.extent * s_m / 2.0, 1e-6);
    const double cell = grid.interiorCount() ? std::sqrt(grid.area / double(grid.interiorCount())) * s_m : largest;
    const double finest = std::min(largest, std::max(kFinestInitialThicknessM, 3.0 * cell));
    // Each film is stretched onto its own range, its surfactant from its own mean thickness.
    const std::vector<FilmPhysics> films = filmPhysics(params, grid.patches);
    const std::vector<uint32_t> film_of = filmOfPatch(params, grid.patches);
    std::vector<double> raw(s.cells.size(), 0.0);
    std::vector<double> low(films.size(), INFINITY), high(films.size(), -INFINITY);
    forEachInterior(grid, [&](int p, int, int, int i) {
        const glm::dvec3 w = glm::dvec3(glm::vec3(grid.cell_pos[size_t(i)])) * s_m;
        const double height = glm::dot(w, -grid.gravity_direction) / largest;
        double v = -0.5 * height;
        uint64_t octave = 0;
        for (double wavelength = largest; wavelength >= finest * 0.999; wavelength /= 2.0, ++octave)
            v += std::cbrt(wavelength / largest) * (valueNoise(w / wavelength, params.seed + octave) - 0.5);
        raw[size_t(i)] = v;
        const uint32_t f = film_of[size_t(p)];
        low[f] = std::min(low[f], v);
        high[f] = std::max(high[f], v);
    });
    forEachInterior(grid, [&](int p, int, int, int i) {
        const uint32_t f = film_of[size_t(p)];
        const double t = high[f] > low[f] ? (raw[size_t(i)] - low[f]) / (high[f] - low[f]) : 0.5;
        const double h = films[f].thickness_min_nm + (films[f].thickness_max_nm - films[f].thickness_min_nm) * t;
        s.cells[size_t(i)] = glm::vec4(0.0f, 0.0f, float(h), 0.0f);
    });
    s.volume_targets = filmVolumes(grid, params, s.cells);
    std::vector<double> area(films.size(), 0.0);
    forEachInterior(grid, [&](int p, int, int, int i) { area[film_of[size_t(p)]] += grid.cell_pos[size_t(i)].w; });
    const StateSlot g = stateSlot(stateField("surfactant"));
    const double cells_per_patch = double(grid.n) * grid.n;
    const size_t per_patch = grid.cellCount() / std::max<size_t>(grid.patches, 1);
    for (size_t i = 0; i < grid.cellCount(); ++i) {
        const uint32_t f = film_of[std::min<size_t>(i / per_patch, grid.patches - 1)];
        // One film: the whole surface's area (grid.area), as the mean has always been taken.
        const double film_area = films.size() == 1 ? grid.area : area[f] / cells_per_patch;
        const double h_mean = film_area > 0 ? s.volume_targets[f] / film_area : 0.0;
        if (h_mean > 0)
            s.cells[g.plane * grid.cellCount() + i][int(g.lane)] =
                float(params.uniform_surfactant ? films[f].surfactant : films[f].surfactant * s.cells[i].z / h_mean);
    }
    s.surfactant_targets = fieldIntegrals(grid, params, s.cells, "surfactant");
    return s;
}

namespace {

double integral(const FluidGrid& grid, const std::vector<glm::vec4>& cells, StateSlot slot) {
    double v = 0;
    const double inv_cells = 1.0 / (double(grid.n) * grid.n);
    forEachInterior(grid, [&](int, int, int, int i) {
        v += double(cells[slot.plane * grid.cellCount() + size_t(i)][int(slot.lane)]) * grid.cell_pos[size_t(i)].w * inv_cells;
    });
    return v;
}

} // namespace

double filmVolume(const FluidGrid& grid, const std::vector<glm::vec4>& cells) {
    return integral(grid, cells, stateSlot(stateField("thickness")));
}

double fieldIntegral(const FluidGrid& grid, const std::vector<glm::vec4>& cells, const char* field) {
    const StateField& f = stateField(field);
    if (f.count != 1) throw std::logic_error(std::string("fieldIntegral: ") + field + " has more than one component");
    return integral(grid, cells, stateSlot(f));
}

namespace {

std::vector<double> filmIntegrals(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells, StateSlot slot) {
    const std::vector<uint32_t> film_of = filmOfPatch(params, grid.patches);
    std::vector<double> v(filmPhysics(params, grid.patches).size(), 0.0);
    const double inv_cells = 1.0 / (double(grid.n) * grid.n);
    forEachInterior(grid, [&](int p, int, int, int i) {
        v[film_of[size_t(p)]] +=
            double(cells[slot.plane * grid.cellCount() + size_t(i)][int(slot.lane)]) * grid.cell_pos[size_t(i)].w * inv_cells;
    });
    return v;
}

} // namespace

std::vector<double> filmVolumes(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells) {
    return filmIntegrals(grid, params, cells, stateSlot(stateField("thickness")));
}

std::vector<double> fieldIntegrals(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells,
                                   const char* field) {
    const StateField& f = stateField(field);
    if (f.count != 1) throw std::logic_error(std::string("fieldIntegrals: ") + field + " has more than one component");
    return filmIntegrals(grid, params, cells, stateSlot(f));
}

glm::dvec3 worldVelocity(const FluidGrid& grid, const FluidParams& params, uint32_t cell, glm::vec4 state) {
    return params.metres_per_unit *
           (double(state.x) * glm::dvec3(glm::vec3(grid.cell_pu[cell])) + double(state.y) * glm::dvec3(glm::vec3(grid.cell_pv[cell])));
}

namespace {

// Whether the burst's front has passed cell i (its record's w is set then): no film is there.
bool sweptByBurst(const std::vector<glm::vec4>* burst_record, uint32_t i) { return burst_record && (*burst_record)[i].w != 0.0f; }

} // namespace

FilmFigures filmFigures(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells, double above_nm,
                        const std::vector<glm::vec4>* burst_record, PatchRange patches) {
    FilmFigures f;
    const double s2 = params.metres_per_unit * params.metres_per_unit, inv_cells = 1.0 / (double(grid.n) * grid.n);
    const StateSlot g = stateSlot(stateField("surfactant"));
    double area = 0, below = 0, above = 0, film_volume_m3 = 0;
    f.thickness_min_nm = INFINITY;
    f.thickness_max_nm = -INFINITY;
    for (size_t k = 0; k < cells.size(); ++k)
        for (int c = 0; c < 4; ++c) f.nonfinite += !std::isfinite(cells[k][c]);
    forEachInterior(grid, [&](int p, int, int, int index) {
        if (!patches.has(p)) return;
        const uint32_t i = uint32_t(index);
        const glm::vec4 c = cells[i];
        const double a = grid.cell_pos[i].w * inv_cells * s2, h = c.z;
        const glm::dvec3 u = worldVelocity(grid, params, i, c);
        f.volume_m3 += h * 1e-9 * a;
        f.surfactant_mol += double(cells[g.plane * grid.cellCount() + i][int(g.lane)]) * a;
        if (sweptByBurst(burst_record, i)) return; // the burst's front has passed: the state keeps the liquid, the film is not there
        area += a;
        film_volume_m3 += h * 1e-9 * a;
        f.kinetic_energy_j += 0.5 * kLiquidDensity * h * 1e-9 * a * glm::dot(u, u);
        f.thickness_min_nm = std::min(f.thickness_min_nm, h);
        f.thickness_max_nm = std::max(f.thickness_max_nm, h);
        if (h < params.rupture_nm) below += a;
        if (h > above_nm) above += a;
    });
    if (!(area > 0)) f.thickness_min_nm = f.thickness_max_nm = 0; // no film left
    if (area > 0) {
        f.thickness_mean_nm = film_volume_m3 * 1e9 / area;
        f.below_rupture_fraction = below / area;
        f.above_nm_fraction = above / area;
    }
    return f;
}

FilmPattern filmPattern(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells,
                        const std::vector<glm::vec4>* burst_record) {
    FilmPattern f;
    // Over each quad of neighbouring cell centres (x, y) to (x + 1, y + 1) of a patch: the
    // thickness's gradient from its two edge differences, and the vorticity from the velocity's
    // circulation around the quad (Stokes), both in world units.
    double gradient_area = 0, gradient_sum = 0;
    for (uint32_t p = 0; p < grid.patches; ++p)
        for (int y = 0; y + 1 < int(grid.n); ++y)
            for (int x = 0; x + 1 < int(grid.n); ++x) {
                const uint32_t corner[4] = {grid.index(int(p), x, y), grid.index(int(p), x + 1, y), grid.index(int(p), x + 1, y + 1),
                                            grid.index(int(p), x, y + 1)};
                if (std::any_of(std::begin(corner), std::end(corner), [&](uint32_t i) { return sweptByBurst(burst_record, i); })) continue;
                glm::dvec3 position[4], velocity[4];
                for (int k = 0; k < 4; ++k) {
                    position[k] = params.metres_per_unit * glm::dvec3(glm::vec3(grid.cell_pos[corner[k]]));
                    velocity[k] = worldVelocity(grid, params, corner[k], cells[corner[k]]);
                }
                const glm::dvec3 along_x = position[1] - position[0], along_y = position[3] - position[0];
                const double quad_area = glm::length(glm::cross(along_x, along_y));
                if (!(quad_area > 0)) continue;
                const double dx_mm = 1e3 * glm::length(along_x), dy_mm = 1e3 * glm::length(along_y);
                const double gx = (double(cells[corner[1]].z) - cells[corner[0]].z) / dx_mm;
                const double gy = (double(cells[corner[3]].z) - cells[corner[0]].z) / dy_mm;
                gradient_sum += std::sqrt(gx * gx + gy * gy) * quad_area;
                gradient_area += quad_area;
                double circulation = 0;
                for (int k = 0; k < 4; ++k)
                    circulation += 0.5 * glm::dot(velocity[k] + velocity[(k + 1) % 4], position[(k + 1) % 4] - position[k]);
                const double vorticity = circulation / quad_area;
                f.enstrophy_m2_per_s2 += vorticity * vorticity * quad_area;
            }
    if (gradient_area > 0) f.thickness_gradient_nm_per_mm = gradient_sum / gradient_area;
    return f;
}

CheckpointInfo checkpointInfo(const FluidGrid& grid, const FluidParams& params) {
    CheckpointInfo info;
    info.patches = grid.patches;
    info.resolution = grid.n;
    info.coarse_cells = grid.coarseLevelsCellCount();
    info.seed = params.seed;
    info.geometry_fingerprint = checksum(grid.cell_pos.data(), grid.cell_pos.size() * sizeof(glm::vec4));
    info.film_area = grid.area;
    info.physics = params;
    // What the model makes of the defaults: a checkpoint records the values the run used.
    info.physics.viscosity = modelViscosity(params);
    info.physics.gravity = modelGravity(params);
    info.physics.air_friction = airFriction(params, grid.extent * params.metres_per_unit);
    return info;
}

uint64_t animationFingerprint(size_t index, const std::string& name) {
    const std::string played = std::to_string(index) + ":" + name;
    return checksum(played.data(), played.size()) | 1;
}

void saveFluidState(const std::string& path, const FluidState& state, const CheckpointInfo& info) {
    if (state.pressure_previous.size() != state.pressure.size()) throw std::logic_error("saveFluidState: pressure sizes differ");
    Header h{};
    std::memcpy(h.magic, kMagic, 8);
    h.version = kVersion;
    h.patches = info.patches;
    h.resolution = info.resolution;
    h.flags = physicsFlags(info.physics);
    h.seed = info.seed;
    h.steps = state.steps;
    h.time = state.time;
    h.volume_target = state.volumeTarget();
    h.surfactant_target = state.surfactantTarget();
    h.film_area = info.film_area;
    h.geometry_fingerprint = info.geometry_fingerprint;
    h.field_table = fieldTableFingerprint();
    for (size_t k = 0; k < kPhysicsCount; ++k) h.physics[k] = info.physics.*physicsMember(k);
    h.cell_count = state.cells.size();
    h.pressure_count = state.pressure.size();
    h.coefficient_count = state.coarse_film_coefficients.size();
    if (state.volume_targets.size() != state.surfactant_targets.size()) throw std::logic_error("saveFluidState: film targets differ");
    h.film_count = state.volume_targets.size();
    h.shape_count = state.shape.size();
    h.animation = info.animation;
    if (info.shot) {
        h.shot_recorded = 1;
        h.shot_steps_per_frame = info.shot->steps_per_frame;
        h.shot_prewarm = info.shot->prewarm;
        h.shot_first_number = info.shot->first_number;
    }
    if (h.coefficient_count != 0 && h.coefficient_count != info.coarse_cells)
        throw std::logic_error("saveFluidState: film coefficients for another grid");
    // The header's place first, filled in once the payload's checksum is known: one copy of the state.
    std::string file(sizeof h, '\0');
    auto append = [&](const auto& v) { file.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0])); };
    append(state.cells);
    append(state.pressure);
    append(state.pressure_previous);
    append(state.coarse_film_coefficients);
    std::vector<double> targets;
    for (size_t f = 0; f < h.film_count; ++f) targets.insert(targets.end(), {state.volume_targets[f], state.surfactant_targets[f]});
    append(targets);
    append(state.shape);
    h.file_checksum = fileChecksum(h, std::string_view(file).substr(sizeof h));
    std::memcpy(file.data(), &h, sizeof h);
    writeFileAtomically(path, file);
}

FluidState parseFluidState(const std::string& path, const std::string& bytes, const CheckpointInfo& expected) {
    auto fail = [&](const std::string& what) -> void { throw InputError(path + ": " + what); };
    Header h{};
    if (bytes.size() < sizeof kMagic + sizeof h.version || std::memcmp(bytes.data(), kMagic, 8) != 0) fail("not a bubble flow checkpoint");
    // The version first: another version's header has another size.
    std::memcpy(&h.version, bytes.data() + sizeof kMagic, sizeof h.version);
    if (h.version != kVersion)
        fail("checkpoint version " + std::to_string(h.version) + ", this bubble reads version " + std::to_string(kVersion) +
             (h.version < kVersion ? " (written by an older bubble: run the flow again to write it)" : ""));
    if (bytes.size() < sizeof h) fail("checkpoint is truncated");
    std::memcpy(&h, bytes.data(), sizeof h);
    if (!settingProblem(settingRange("resolution"), h.resolution).empty() || h.patches == 0 || h.patches > (1u << 24))
        fail("checkpoint grid of " + std::to_string(h.patches) + " patches at " + std::to_string(h.resolution) +
             " cells is out of range (corrupt file)");
    const size_t cells = size_t(h.patches) * (h.resolution + 2) * (h.resolution + 2);
    const size_t state_size = cells * BUBBLE_STATE_PLANES;
    // The coarser levels hold fewer cells than the grid; the grid's check below pins their count.
    if (h.cell_count != state_size || h.pressure_count != cells || h.coefficient_count >= cells || h.film_count == 0 ||
        h.film_count > BUBBLE_MAX_FILMS || h.shape_count > (uint64_t(1) << 20))
        fail("checkpoint sizes are inconsistent");
    const std::string_view payload = std::string_view(bytes).substr(sizeof h);
    const size_t payload_bytes = state_size * sizeof(glm::vec4) + 2 * cells * sizeof(float) + h.coefficient_count * sizeof(glm::vec2) +
                                 (2 * h.film_count + h.shape_count) * sizeof(double);
    if (payload.size() < payload_bytes) fail("checkpoint is truncated");
    if (payload.size() > payload_bytes) fail("checkpoint has trailing bytes");
    if (fileChecksum(h, payload) != h.file_checksum) fail("checkpoint checksum does not match (corrupt file)");
    // The checksum holds: what follows finds a file written by another scene or setting, or by
    // a bubble with a bug, never a flipped bit.
    if (h.patches != expected.patches || h.resolution != expected.resolution)
        fail("checkpoint is for " + std::to_string(h.patches) + " patches at " + std::to_string(h.resolution) +
             " cells, the scene has " + std::to_string(expected.patches) + " patches at " + std::to_string(expected.resolution));
    if (h.coefficient_count != 0 && h.coefficient_count != expected.coarse_cells) fail("checkpoint sizes are inconsistent");
    if (const size_t films = filmPhysics(expected.physics, h.patches).size(); h.film_count != films)
        fail("checkpoint holds " + std::to_string(h.film_count) + " films, the scene has " + std::to_string(films) +
             " (its mesh nodes that are not props)");
    if ((h.shape_count == 0) != (expected.shape_count == 0))
        fail(std::string("checkpoint was written with shape dynamics ") + (h.shape_count ? "on" : "off") + ", this run has it " +
             (expected.shape_count ? "on" : "off"));
    if (h.animation != expected.animation)
        fail(std::string("checkpoint was written with ") + (h.animation ? "an animation" : "no animation") + " moving the scene's meshes, " +
             (expected.animation ? (h.animation ? "this run plays another" : "this run plays one") : "this run plays none") +
             " (--animation): its film lies on another surface");
    if (h.shape_count != expected.shape_count)
        fail("checkpoint's shape holds " + std::to_string(h.shape_count) + " numbers, this run's " + std::to_string(expected.shape_count) +
             " (written by another version)");
    if (h.field_table != fieldTableFingerprint())
        fail("checkpoint holds other state fields than this bubble's (written by another version)");
    if (h.geometry_fingerprint != expected.geometry_fingerprint)
        fail("checkpoint was written for other geometry (film area " + number(h.film_area) + ", this scene's " +
             number(expected.film_area) + "): another mesh, or the same one moved, scaled or edited");
    if (h.seed != expected.seed)
        fail("checkpoint was written with --seed " + std::to_string(h.seed) + ", this run has " + std::to_string(expected.seed));
    // The model first: its defaults make the physics differ too, which is not the cause.
    const auto modelName = [](uint32_t flags) { return flags & 4 ? "stam" : "chemomechanical"; };
    if ((h.flags & 4) != (physicsFlags(expected.physics) & 4))
        fail(std::string("checkpoint was written with --model ") + modelName(h.flags) + ", this run has --model " +
             modelName(physicsFlags(expected.physics)));
    for (size_t k = 0; k < kPhysicsCount; ++k) {
        const double want = expected.physics.*physicsMember(k);
        if (h.physics[k] != want)
            fail("checkpoint was written with " + physicsName(k) + " " + number(h.physics[k]) +
                 ", this run has " + number(want));
    }
    if (h.shot_recorded > 1) fail("checkpoint's shot record is corrupt");
    if (h.shot_recorded && expected.shot) {
        const std::pair<const char*, uint64_t> written[] = {{"--steps-per-frame", h.shot_steps_per_frame},
                                                            {"--prewarm", h.shot_prewarm},
                                                            {"--first-number", h.shot_first_number}};
        const uint64_t wanted[] = {expected.shot->steps_per_frame, expected.shot->prewarm, expected.shot->first_number};
        for (size_t k = 0; k < 3; ++k)
            if (written[k].second != wanted[k])
                fail(std::string("checkpoint is a frame of a shot with ") + written[k].first + " " + std::to_string(written[k].second) +
                     ", this run's shot has " + std::to_string(wanted[k]) + " (its frames would come at other times)");
    }
    // The model was compared above: what is left is the seed-faithful film or the advection.
    if (const uint32_t run = physicsFlags(expected.physics); h.flags != run) {
        if ((h.flags ^ run) & 1u)
            fail(std::string("checkpoint was written ") + (h.flags & 1u ? "with" : "without") + " --seed-faithful, this run is " +
                 (run & 1u ? "with" : "without") + " it");
        fail(std::string("checkpoint was written with ") + (h.flags & 2u ? "--maccormack" : "--semi-lagrangian") +
             " advection, this run has " + (run & 2u ? "--maccormack" : "--semi-lagrangian"));
    }
    if (!(std::isfinite(h.time) && h.time >= 0 && h.time < 1e12)) fail("checkpoint time " + number(h.time) + " s is not a valid time");
    if (h.steps > (uint64_t(1) << 40)) fail("checkpoint step count " + std::to_string(h.steps) + " is out of range");
    if (!(std::isfinite(h.volume_target) && h.volume_target > 0 && h.volume_target < 1e30))
        fail("checkpoint film volume " + number(h.volume_target) + " is not a positive volume");
    if (!(std::isfinite(h.surfactant_target) && h.surfactant_target >= 0 && h.surfactant_target < 1e30))
        fail("checkpoint surfactant " + number(h.surfactant_target) + " is not a valid amount");
    FluidState s;
    s.cells.resize(state_size);
    s.pressure.resize(cells);
    s.pressure_previous.resize(cells);
    s.steps = h.steps;
    s.time = h.time;
    const char* p = payload.data();
    const size_t state_bytes = state_size * sizeof(glm::vec4);
    std::memcpy(s.cells.data(), p, state_bytes);
    std::memcpy(s.pressure.data(), p + state_bytes, cells * sizeof(float));
    std::memcpy(s.pressure_previous.data(), p + state_bytes + cells * sizeof(float), cells * sizeof(float));
    s.coarse_film_coefficients.resize(h.coefficient_count);
    std::memcpy(s.coarse_film_coefficients.data(), p + state_bytes + 2 * cells * sizeof(float), h.coefficient_count * sizeof(glm::vec2));
    std::vector<double> targets(2 * h.film_count);
    std::memcpy(targets.data(), p + state_bytes + 2 * cells * sizeof(float) + h.coefficient_count * sizeof(glm::vec2),
                targets.size() * sizeof(double));
    for (size_t f = 0; f < h.film_count; ++f) {
        const double volume = targets[2 * f], surfactant = targets[2 * f + 1];
        if (!(std::isfinite(volume) && volume > 0 && volume < 1e30))
            fail("checkpoint film " + std::to_string(f) + "'s volume " + number(volume) + " is not a positive volume");
        if (!(std::isfinite(surfactant) && surfactant >= 0 && surfactant < 1e30))
            fail("checkpoint film " + std::to_string(f) + "'s surfactant " + number(surfactant) + " is not a valid amount");
        s.volume_targets.push_back(volume);
        s.surfactant_targets.push_back(surfactant);
    }
    s.shape.resize(h.shape_count);
    std::memcpy(s.shape.data(), p + state_bytes + 2 * cells * sizeof(float) + h.coefficient_count * sizeof(glm::vec2) + targets.size() * sizeof(double),
                s.shape.size() * sizeof(double));
    for (double x : s.shape)
        if (!std::isfinite(x)) fail("checkpoint holds non-finite values");
    for (const auto& c : s.cells)
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) || !std::isfinite(c.w))
            fail("checkpoint holds non-finite values");
    for (size_t i = 0; i < cells; ++i)
        if (!std::isfinite(s.pressure[i]) || !std::isfinite(s.pressure_previous[i])) fail("checkpoint holds non-finite values");
    for (const glm::vec2& c : s.coarse_film_coefficients)
        if (!std::isfinite(c.x) || !std::isfinite(c.y)) fail("checkpoint holds non-finite values");
    return s;
}

void resumeFilmTargets(FluidState& state, const FluidGrid& grid, const FluidParams& params) {
    const size_t films = filmPhysics(params, grid.patches).size();
    if (state.volume_targets.size() == films && state.surfactant_targets.size() == films) return;
    state.volume_targets = filmVolumes(grid, params, state.cells);
    state.surfactant_targets = fieldIntegrals(grid, params, state.cells, "surfactant");
}

FluidState loadFluidState(const std::string& path, const CheckpointInfo& expected) {
    // Refuse before reading what no grid could fill: 1024 cells a side on 100k patches.
    const uint64_t limit = uint64_t(24) << 32; // 96 GiB: larger than any grid bubble builds here
    return parseFluidState(path, readInputFile(path, "a checkpoint", limit), expected);
}

} // namespace bubble
