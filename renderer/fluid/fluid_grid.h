#pragma once
// The fluid's grids on the patch atlas: per cell and per face the metric from the limit
// surface derivatives, and the ghost-cell gather table that couples the patches; below the
// grid, ever coarser levels for the pressure's multigrid solve. The same arrays feed the CPU
// reference and the GPU passes (layout in shaders/common/fluid.h, whose index this uses).
#include "subdiv/subdivision_surface.h"

#include "common/fluid.h"

#include <map>
#include <memory>
#include <mutex>
#include <vector>

namespace bubble {

// One level of the multigrid hierarchy: its cells start at `base` in the concatenated arrays
// (coef, the pressure), its ghost entries (4n + 4 per patch) at `ghost_first`.
struct GridLevel {
    uint32_t n = 0;
    uint32_t base = 0;
    uint32_t ghost_first = 0;
};

// What the cage's connectivity fixes: the grid's size, how the patches meet, every multigrid
// level and its ghost gather table. A surface that moves keeps it.
struct FluidTopology {
    uint32_t n = 0;       // cells per patch side
    uint32_t patches = 0;
    // Its geometry changes between steps (an animated or deforming surface): spectral radii
    // that would be measured anew every step are bounded instead (diffusionRadius).
    bool moving = false;
    std::vector<glm::uvec4> edges;   // per patch: neighbour + 1 and frame transform per edge
    // Every level, this grid first (level 0), then ceil(n / 2) cells a side each, down to 2.
    std::vector<GridLevel> levels;
    // Ghost gather table of every level (level 0's entries first), indices into all levels.
    std::vector<gpu::GhostEntry> ghosts;
    std::vector<gpu::GhostSource> sources;
    // Below the patches' coarsest level, where it has many cells, aggregate levels (fluid.h's
    // kAggregate*): their unknowns follow every level's cells in the pressure and right-hand
    // side arrays; `aggregates` holds their tables and Stam's operator's entries (the film's
    // solve builds its own; the entries are rewritten with the geometry).
    struct AggregateLevel {
        uint32_t rows = 0, base = 0, entries = 0;
    };
    std::vector<AggregateLevel> aggregate_levels;
    std::vector<uint32_t> aggregates;

    uint32_t stride() const { return uint32_t(gpu::fluidStride(n)); }
    uint32_t cellsPerPatch() const { return uint32_t(gpu::fluidCellsPerPatch(n)); }
    size_t cellCount() const { return size_t(patches) * cellsPerPatch(); }
    size_t interiorCount() const { return size_t(patches) * n * n; }
    size_t ghostCount() const { return size_t(patches) * (4 * n + 4); } // level 0 entries, first in `ghosts`
    uint32_t index(int patch, int x, int y) const { return uint32_t(gpu::fluidIndex(n, patch, x, y)); } // fluid.h's index
};

// What the surface's shape gives on that topology: the metric at cells and faces, the
// operators' coefficients on every level, and the figures measured from them.
struct FluidGeometry {
    glm::dvec3 gravity_direction{0, -1, 0};
    std::vector<glm::vec4> cell_pos; // position, sqrt(det g)
    std::vector<glm::vec4> cell_inv; // g^11, g^12, g^22, height against gravity (ghosts too)
    std::vector<glm::vec4> cell_pu;  // dP/du
    std::vector<glm::vec4> cell_pv;  // dP/dv
    std::vector<glm::vec4> face_u;   // left face of each cell: sqrt g g^11, sqrt g, drain, -
    std::vector<glm::vec4> face_v;   // bottom face: sqrt g g^22, sqrt g, drain, -
    double area = 0;                 // of the whole surface
    double stratification_length = 0; // the drainage's scale height, scene units
    double extent = 0;               // the largest side of the surface's bounding box, scene units
    glm::dvec3 box_low{0.0}, box_high{0.0}; // that box: its interior cells' positions, scene units
    // Per cell of every level, the Laplace-Beltrami stencil: sqrt g g^11 on the left face,
    // sqrt g g^22 on the bottom face, sqrt g g^12 at the bottom-left corner (0 on the patch
    // perimeter), and the diagonal A_ii.
    std::vector<glm::vec4> coef;
    // The multigrid's operator for the Laplace-Beltrami (fluid.h): the stencil with no diagonal
    // term. Stam's pressure solve uses it as it is; the film's solve builds its own each step.
    std::vector<glm::vec4> laplacian_operator;
    uint32_t coarse_sweeps = 0; // Chebyshev-accelerated Jacobi sweeps that solve the coarsest level
    double coarse_rho = 0;      // the spectral radius of its damped Jacobi sweep (planCoarseSolve)
    // The implicit diffusion's sweep radius per rung of kappa dt (diffusionWeights): measured
    // when first asked for, shared by this grid's copies and every solver on it.
    struct DiffusionRadii {
        std::mutex mutex;
        std::map<int, double> by_rung;
    };
    std::shared_ptr<DiffusionRadii> diffusion_radii = std::make_shared<DiffusionRadii>();
};

struct FluidGrid : FluidTopology, FluidGeometry {
    size_t allLevelsCellCount() const { return coef.size(); }
    // The patches' levels and the aggregate levels: what the V-cycle's stages number.
    int multigridLevelCount() const { return int(levels.size() + aggregate_levels.size()); }
    // The multigrid's unknowns: every level's cells, then the aggregate levels'.
    size_t multigridUnknownCount() const {
        return aggregate_levels.empty() ? coef.size() : aggregate_levels.back().base + aggregate_levels.back().rows;
    }
    size_t coarseLevelsCellCount() const { return allLevelsCellCount() - cellCount(); } // they follow the grid's cells
    // Bytes of all the grid's arrays (what the GPU holds for geometry).
    size_t geometryBytes() const;
};

// f(patch, x, y, index) for every interior cell of the grid, patch by patch, row by row.
template <typename F> void forEachInterior(const FluidGrid& g, F&& f) {
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < int(g.n); ++y)
            for (int x = 0; x < int(g.n); ++x) f(int(p), x, y, int(g.index(int(p), x, y)));
}

// Cells a side of each multigrid level for a grid of n: n, then ceil(m / 2) each, down to two
// cells a patch side.
std::vector<uint32_t> multigridLevelSides(uint32_t n);

// `n` must pass the resolution's setting range (scene/setting_ranges.h): even, 16 to 512.
FluidGrid buildFluidGrid(const SubdivisionSurface& surface, uint32_t n,
                         glm::dvec3 gravity_direction = glm::dvec3(0, -1, 0));
// The geometry of `grid` again, from `surface` moved to another shape over the same cage
// (LimitSurface::setCagePositions); the topology stays, the spectral radii are measured again
// (the coarsest level's now, the diffusion's when next asked for).
void rebuildFluidGeometry(FluidGrid& grid, const SubdivisionSurface& surface);

// Packs a frame transform as the kernels read it (fluid.h: transformColumn, transformOffset).
uint32_t packTransform(const FrameTransform& t);

} // namespace bubble
