#pragma once
// The flow's state, its initial conditions, and checkpoints: a versioned binary file checked
// on load and written atomically.
#include "fluid/fluid_grid.h"
#include "fluid/fluid_params.h"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace bubble {

struct FluidState {
    // The state's BUBBLE_STATE_PLANES planes, one after the other (fluid.h, state_fields.h);
    // plane 0 is (u^1, u^2, h, surfactant) per cell, ghosts included.
    std::vector<glm::vec4> cells;
    std::vector<float> pressure;   // the last solve's pressure
    std::vector<float> pressure_previous; // the one before: the next solve starts from 2 p - p_previous
    // The film's Marangoni coefficient and compression term per cell of the coarser multigrid
    // levels, level 1 on (FluidGrid::levels), that their operators are built from
    // (FilmCoarseLevels); empty where there are none (a fresh film, Stam's model): the next
    // step restricts them.
    std::vector<glm::vec2> coarse_film_coefficients;
    // Per film (FluidParams::films): what the volume correction keeps, and what the surfactant's
    // keeps (mol/m^2 x scene units^2).
    std::vector<double> volume_targets, surfactant_targets;
    // The bubble's own shape (FilmShapes::state: amplitudes and velocities); empty where the
    // shape is the scene's.
    std::vector<double> shape;
    double volumeTarget() const { return sum(volume_targets); } // over the films
    double surfactantTarget() const { return sum(surfactant_targets); }
    uint64_t steps = 0;
    double time = 0;

private:
    static double sum(const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return s;
    }
};

// vec4s of the state on this grid: every plane of every cell.
inline size_t stateSize(const FluidGrid& grid) { return grid.cellCount() * BUBBLE_STATE_PLANES; }

// Thickness from the range with seeded smooth noise over world position (seamless across
// patches), surfactant G0 h / h_mean (as in a film drawn from one solution; G0 with
// uniform_surfactant), and rest.
FluidState initialFluidState(const FluidGrid& grid, const FluidParams& params);

// Film volume: sum of h sqrt(g) / N^2 over interior cells (nm x scene area).
double filmVolume(const FluidGrid& grid, const std::vector<glm::vec4>& cells);
// The same integral of any one-component field of the table ("surfactant": mol/m^2 x scene area).
double fieldIntegral(const FluidGrid& grid, const std::vector<glm::vec4>& cells, const char* field);
// The same per film (FluidParams::films), in film order.
std::vector<double> filmVolumes(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells);
std::vector<double> fieldIntegrals(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells,
                                   const char* field);

// What `simulate` reports of a state, in SI units (the film's two faces counted once for the
// surfactant, as G is per face).
struct FilmFigures {
    double volume_m3 = 0;
    double surfactant_mol = 0;
    double kinetic_energy_j = 0; // 1/2 rho h |u|^2 over the film's area
    double thickness_min_nm = 0, thickness_mean_nm = 0, thickness_max_nm = 0;
    double below_rupture_fraction = 0; // of the area thinner than the rupture thickness (0 where it is off)
    double above_nm_fraction = 0;      // of the area thicker than `above_nm`
    long nonfinite = 0;                // values in the state
};
// With a burst's record (burst/, a cell's w non-zero once the front has passed it), the film's
// figures but the volume and the surfactant cover the film still there: 0 once it is gone.
// Patches first to end: one film's (FilmPhysics); the default covers the whole grid.
struct PatchRange {
    uint32_t first = 0, end = UINT32_MAX;
    bool has(int patch) const { return uint32_t(patch) >= first && uint32_t(patch) < end; }
    bool whole() const { return first == 0 && end == UINT32_MAX; }
};
FilmFigures filmFigures(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells,
                        double above_nm = INFINITY, const std::vector<glm::vec4>* burst_record = nullptr, PatchRange patches = {});

// What the eye reads of the film (simulate's stats and trace): the thickness's change between
// neighbouring cells of a patch per mm, area-weighted, and the enstrophy, the integral of the
// vorticity squared over the film; with a burst's record, over the film still there. Apart from
// filmFigures, which the flow's guard takes every few steps and needs none of this.
struct FilmPattern {
    double thickness_gradient_nm_per_mm = 0;
    double enstrophy_m2_per_s2 = 0;
};
FilmPattern filmPattern(const FluidGrid& grid, const FluidParams& params, const std::vector<glm::vec4>& cells,
                        const std::vector<glm::vec4>* burst_record = nullptr);

// A cell's world velocity in m/s from its contravariant components.
glm::dvec3 worldVelocity(const FluidGrid& grid, const FluidParams& params, uint32_t cell, glm::vec4 state);

// What a checkpoint must match to be resumed: the grid, the geometry it was built on (a
// fingerprint of every cell's world position and area, so the same mesh moved, scaled or
// edited is refused) and the physics settings that shape the flow.
// The timing of the shot whose frames checkpoints hold (--state-pattern): frame f is the flow
// after prewarm + (f - first_number) x steps_per_frame steps.
struct ShotTiming {
    uint64_t steps_per_frame = 0, prewarm = 0, first_number = 0;
};
struct CheckpointInfo {
    uint32_t patches = 0, resolution = 0;
    size_t coarse_cells = 0; // of the multigrid's coarser levels (FluidState::coarse_film_coefficients)
    uint64_t seed = 0;
    uint64_t geometry_fingerprint = 0;
    double film_area = 0;
    FluidParams physics;
    // Written as a shot's frame: recorded; resumed as one: a checkpoint of another timing is
    // refused (one written outside a shot has none to compare).
    std::optional<ShotTiming> shot;
    // The numbers of the bubble's own shape the run keeps (0: its shape is the scene's); with
    // it, geometry_fingerprint, film_area and physics are the scene's shape's, not the moved one's.
    size_t shape_count = 0;
    // The animation that moves the surface (a hash of its index and name; 0: none): its film lies
    // on that animation's pose, which a run playing another would not have.
    uint64_t animation = 0;
};
CheckpointInfo checkpointInfo(const FluidGrid& grid, const FluidParams& params);
// CheckpointInfo::animation for the animation at `index` of the scene's, named `name` (never 0).
uint64_t animationFingerprint(size_t index, const std::string& name);

// The whole file is covered by a checksum and every header value is range-checked; throws
// InputError naming the file and what differs (grid, geometry, a physics setting) or is wrong.
void saveFluidState(const std::string& path, const FluidState& state, const CheckpointInfo& info);
FluidState loadFluidState(const std::string& path, const CheckpointInfo& expected);
// A state without its films' targets (one made by hand) takes each film's amounts in its cells.
void resumeFilmTargets(FluidState& state, const FluidGrid& grid, const FluidParams& params);
// The same from bytes in memory (the fuzz target's entry).
FluidState parseFluidState(const std::string& name, const std::string& bytes, const CheckpointInfo& expected);

} // namespace bubble
