#pragma once
// The burst's passes on its record (common/burst.h), on the CPU or the GPU: both run the same
// kernels (common/burst_kernels.h) in the same order, so tests swap one for the other.
#include "fluid/fluid_grid.h"

#include "common/burst.h"

#include <vector>

namespace bubble {

class BurstEngine {
public:
    virtual ~BurstEngine() = default;
    // No front anywhere; every cell holds its film.
    virtual void reset() = 0;
    // The seed pass (push.mode kSeedRupture or kSeedPoint), its ghosts filled: how many cells it
    // started the front in.
    virtual uint32_t seed(const gpu::BurstPush& push) = 0;
    // One sub-step ending at push.time: relax, ghosts, relax, ghosts, give, ghosts, take, ghosts.
    virtual void subStep(const gpu::BurstPush& push) = 0;
    // Cells whose film the rim has taken, so far.
    virtual uint32_t swept() = 0;
    // The record of every cell (ghosts included).
    virtual std::vector<glm::vec4> record() = 0;
    // The grid has a new geometry (rebuildFluidGeometry): the front measures on the new shape.
    virtual void geometryChanged() = 0;
};

// The grid's cell positions with the ghost cells' filled from their sources (the flow's grid
// leaves them zero: its kernels never read them), for the front's distances across edges.
std::vector<glm::vec4> burstCellPositions(const FluidGrid& grid);
// The surface's unit normal at every interior cell (zero at ghosts), for the droplets.
std::vector<glm::vec4> burstCellNormals(const FluidGrid& grid);

} // namespace bubble
