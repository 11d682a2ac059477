#pragma once
// The flow's state, its initial conditions, and checkpoints: a versioned binary file checked
// on load and written atomically.
#include "fluid/fluid_grid.h"
#include "fluid/fluid_params.h"

#include <string>
#include <vector>

namespace bubble {

struct FluidState {
    std::vector<glm::vec4> cells;  // (u^1, u^2, h, dye) per cell, ghosts included
    std::vector<float> pressure;   // the last solve's pressure
    std::vector<float> pressure_previous; // the one before: the next solve starts from 2 p - p_previous
    double volume_target = 0;      // what the volume correction keeps
    uint64_t steps = 0;
    double time = 0;
};

// Thickness from the range with seeded smooth noise over world position (seamless across
// patches), a dye band, and rest.
FluidState initialFluidState(const FluidGrid& grid, const FluidParams& params);

// Film volume: sum of h sqrt(g) / N^2 over interior cells (nm x scene area).
double filmVolume(const FluidGrid& grid, const std::vector<glm::vec4>& cells);

struct CheckpointInfo {
    uint32_t patches, resolution;
    uint64_t seed;
};

// Throws InputError naming the file for anything that does not match (magic, version, sizes,
// checksum, a different grid).
void saveFluidState(const std::string& path, const FluidState& state, const CheckpointInfo& info);
FluidState loadFluidState(const std::string& path, const CheckpointInfo& expected);

} // namespace bubble
