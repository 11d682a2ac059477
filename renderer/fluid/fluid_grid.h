#pragma once
// The fluid's grids on the patch atlas: per cell and per face the metric from the limit
// surface derivatives, and the ghost-cell gather table that couples the patches. The same
// arrays feed the CPU reference and the GPU passes (layout in shaders/common/fluid.h).
#include "subdiv/subdivision_surface.h"

#include "common/fluid.h"

#include <vector>

namespace bubble {

struct FluidGrid {
    uint32_t n = 0;       // cells per patch side
    uint32_t patches = 0;
    glm::dvec3 gravity_direction{0, -1, 0};

    std::vector<glm::vec4> cell_pos; // position, sqrt(det g)
    std::vector<glm::vec4> cell_inv; // g^11, g^12, g^22, -
    std::vector<glm::vec4> cell_pu;  // dP/du
    std::vector<glm::vec4> cell_pv;  // dP/dv
    std::vector<glm::vec4> face_u;   // left face of each cell: sqrt g g^11, sqrt g, drain, -
    std::vector<glm::vec4> face_v;   // bottom face: sqrt g g^22, sqrt g, drain, -
    std::vector<float> corner;       // bottom-left corner: sqrt g g^12 (0 on walls and patch corners)
    std::vector<glm::uvec4> edges;   // per patch: neighbour + 1 and frame transform per edge
    std::vector<gpu::GhostEntry> ghosts;
    std::vector<gpu::GhostSource> sources;
    double area = 0;                 // of the whole surface

    uint32_t stride() const { return n + 2; }
    uint32_t cellsPerPatch() const { return stride() * stride(); }
    size_t cellCount() const { return size_t(patches) * cellsPerPatch(); }
    size_t interiorCount() const { return size_t(patches) * n * n; }
    uint32_t index(int patch, int x, int y) const {
        return uint32_t(patch) * cellsPerPatch() + uint32_t(y + 1) * stride() + uint32_t(x + 1);
    }
    // Bytes of all the grid's arrays (what the GPU holds for geometry).
    size_t geometryBytes() const;
};

// `n` must be even (the pressure sweeps colour cells two apart) and at least 4.
FluidGrid buildFluidGrid(const SubdivisionSurface& surface, uint32_t n,
                         glm::dvec3 gravity_direction = glm::dvec3(0, -1, 0));

// Packs a frame transform as the kernels read it (fluid.h: transformColumn, transformOffset).
uint32_t packTransform(const FrameTransform& t);

} // namespace bubble
