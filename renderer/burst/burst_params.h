#pragma once
// How a film bursts (film-physics.md section 5): what ruptures it besides its own thinning
// (FluidParams::rupture_nm), and how frames show the milliseconds it takes.
#include <glm/glm.hpp>

#include <optional>

namespace bubble {

struct BurstParams {
    // Frames show the burst this many times slower than it happens: the default bubble (5 cm
    // radius, 200-900 nm) bursts in about 8 ms from a poke at its top, 2 s of frames.
    double slowdown = 250;
    std::optional<glm::dvec3> at; // world point (scene units): the film ruptures at the surface nearest it...
    double time = 0;              // ...this many simulated seconds into the run
    bool droplets = true;         // the rim sheds droplets where fronts meet and where the film ends
};

} // namespace bubble
