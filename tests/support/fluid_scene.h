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

// f(cell index) for every interior cell of the grid.
template <typename F> void forInterior(const FluidGrid& g, F&& f) {
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < int(g.n); ++y)
            for (int x = 0; x < int(g.n); ++x) f(g.index(int(p), x, y));
}

} // namespace bubble::testing
