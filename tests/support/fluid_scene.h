#pragma once
// A shipped scene's limit surface and a fluid grid on it, for the flow's tests.
#include "fluid/fluid_grid.h"

#include <memory>
#include <string>

namespace bubble::testing {

struct FluidScene {
    SubdivisionSurface surface;
    FluidGrid grid;
};

inline std::unique_ptr<FluidScene> loadFluidScene(const char* name, uint32_t n) {
    auto s = std::make_unique<FluidScene>(FluidScene{loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/" + name), {}});
    s->grid = buildFluidGrid(s->surface, n);
    return s;
}

// f(cell index) for every interior cell of the grid (forEachInterior without the coordinates).
template <typename F> void forInterior(const FluidGrid& g, F&& f) {
    forEachInterior(g, [&](int, int, int, int i) { f(uint32_t(i)); });
}

} // namespace bubble::testing
