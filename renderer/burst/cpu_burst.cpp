#include "burst/cpu_burst.h"

#include <cmath>
#include <stdexcept>

namespace bubble {

using namespace bubble::gpu;
using glm::abs; // not C's int abs
using glm::clamp;
using glm::dot;
using glm::length;
using glm::max;
using glm::min;
using glm::pow;
using glm::sqrt;

// The shared kernels compiled as C++, members of one struct whose accessors read the arrays.
struct CpuBurstEngine::Kernels {
    const FluidGrid* grid = nullptr;
    const vec4* record = nullptr;
    const vec4* film = nullptr;
    const vec4* positions = nullptr;
    const vec4* normals = nullptr;
#include "common/burst_access.h"
#include "common/burst_kernels.h"
};

using Kernels = CpuBurstEngine::Kernels;
vec4 Kernels::loadBurst(int i) { return record[i]; }
vec4 Kernels::loadFilm(int i) { return film[i]; }
vec4 Kernels::loadCellPosition(int i) { return positions[i]; }
vec4 Kernels::loadCellNormal(int i) { return normals[i]; }
uvec4 Kernels::loadPatchEdges(int patch_id) { return grid->edges[size_t(patch_id)]; }
GhostEntry Kernels::loadGhostEntry(uint k) { return grid->ghosts[k]; }
GhostSource Kernels::loadGhostSource(uint k) { return grid->sources[k]; }

std::vector<glm::vec4> burstCellPositions(const FluidGrid& grid) {
    std::vector<glm::vec4> positions = grid.cell_pos;
    for (size_t k = 0; k < grid.ghostCount(); ++k) {
        const GhostEntry& e = grid.ghosts[k];
        glm::vec4 sum(0.0f);
        for (uint32_t s = 0; s < e.count; ++s) sum += grid.cell_pos[grid.sources[e.first + s].cell];
        positions[e.ghost] = sum / float(e.count);
    }
    return positions;
}

std::vector<glm::vec4> burstCellNormals(const FluidGrid& grid) {
    std::vector<glm::vec4> normals(grid.cellCount(), glm::vec4(0.0f));
    for (size_t i = 0; i < normals.size(); ++i) {
        const glm::vec3 n = glm::cross(glm::vec3(grid.cell_pu[i]), glm::vec3(grid.cell_pv[i]));
        if (glm::length(n) > 0) normals[i] = glm::vec4(glm::normalize(n), 0.0f);
    }
    return normals;
}

double burstRimSpeed(const BurstPush& push, glm::vec4 film) { return Kernels{}.rimSpeed(push, film); }

CpuBurstEngine::CpuBurstEngine(const FluidGrid& grid, const std::vector<glm::vec4>& film)
    : grid_(grid), film_(film), positions_(burstCellPositions(grid)), normals_(burstCellNormals(grid)),
      k_(std::make_unique<Kernels>()) {
    if (film.size() < grid.cellCount()) throw std::logic_error("CpuBurstEngine: the film state is smaller than the grid");
    k_->grid = &grid;
    k_->positions = positions_.data();
    k_->normals = normals_.data();
    reset();
}

CpuBurstEngine::~CpuBurstEngine() = default;

void CpuBurstEngine::reset() {
    record_.assign(grid_.cellCount(), glm::vec4(kBurstNever, 0.0f, 0.0f, 0.0f));
    next_ = record_;
    swept_ = 0;
}

// Runs pass(patch, x, y) -> new record over the interior cells, reading record_ and writing
// next_, then makes next_ the record. Its ghosts are stale until fillGhosts, which follows
// every pass and covers them all.
template <typename Pass> void CpuBurstEngine::interiorPass(Pass pass) {
    k_->record = record_.data();
    k_->film = film_.data();
    forEachInterior(grid_, [&](int p, int x, int y, int i) { next_[size_t(i)] = pass(p, x, y); });
    record_.swap(next_);
}

void CpuBurstEngine::fillGhosts() {
    k_->record = record_.data();
    for (size_t k = 0; k < grid_.ghostCount(); ++k) {
        const GhostEntry& e = grid_.ghosts[k];
        const glm::vec4 value = k_->burstGhostValue(e);
        record_[e.ghost] = value; // ghosts read interior cells only
    }
}

uint32_t CpuBurstEngine::seed(const BurstPush& push) {
    uint32_t seeded = 0;
    interiorPass([&](int p, int x, int y) {
        const int i = int(grid_.index(p, x, y));
        const glm::vec4 b = k_->burstSeed(push, i);
        seeded += b.x < record_[size_t(i)].x;
        return b;
    });
    fillGhosts();
    return seeded;
}

void CpuBurstEngine::relax(const BurstPush& push, int passes) {
    for (int r = 0; r < passes; ++r) {
        interiorPass([&](int p, int x, int y) { return k_->burstRelax(push, p, x, y); });
        fillGhosts();
    }
}

void CpuBurstEngine::subStep(const BurstPush& push) {
    relax(push, BUBBLE_BURST_RELAX_PASSES);
    interiorPass([&](int p, int x, int y) {
        const glm::vec4 b = k_->burstGive(push, p, x, y);
        swept_ += b.w != record_[grid_.index(p, x, y)].w;
        return b;
    });
    fillGhosts();
    interiorPass([&](int p, int x, int y) { return k_->burstTake(push, p, x, y); });
    fillGhosts();
}

std::vector<glm::vec4> CpuBurstEngine::drawn(const BurstPush& push) {
    k_->record = record_.data();
    k_->film = film_.data();
    const size_t cells = record_.size();
    std::vector<glm::vec4> out(2 * cells);
    for (size_t i = 0; i < cells; ++i) {
        out[i] = k_->burstDrawn(push, int(i));
        out[cells + i] = k_->burstDroplet(push, int(i));
    }
    return out;
}

void CpuBurstEngine::geometryChanged() {
    positions_ = burstCellPositions(grid_);
    normals_ = burstCellNormals(grid_);
    k_->positions = positions_.data();
    k_->normals = normals_.data();
}

} // namespace bubble
