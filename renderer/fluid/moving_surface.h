#pragma once
// The film on a surface that moves under it over the same topology (an animated mesh, a shape
// with dynamics of its own): what each cell holds is carried from the old geometry to the new.
#include "fluid/fluid_grid.h"

#include <glm/glm.hpp>

#include <vector>

namespace bubble {

// What the carry needs of a geometry before it changes: each cell's area element and tangents.
struct CellFrames {
    std::vector<glm::vec4> pos, pu, pv; // FluidGeometry's cell_pos, cell_pu, cell_pv
};
CellFrames cellFrames(const FluidGeometry& geometry);

// The interior cells of `cells` (the state's plane 0: u^1, u^2, h, G) from the geometry `before`
// onto `grid`'s geometry now. A cell keeps its liquid and its surfactant, h sqrt g and G sqrt g (a
// film stretched to twice its area is half as thick there); its velocity keeps its speed and its
// angle to the patch's u direction, carried from the old tangent frame into the new, so the
// surface's own motion, along its normal or not, adds no flow along it. Ghost cells are left for
// the solver's fill.
void carryFilm(const FluidGrid& grid, const CellFrames& before, std::vector<glm::vec4>& cells);

} // namespace bubble
