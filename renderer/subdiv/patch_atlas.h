#pragma once
// The patch atlas: one fluid patch per cage quad, and how the patches meet. For every patch
// edge, the neighbour patch, its edge, and the map from this patch's (u,v) frame to the
// neighbour's (one of the eight symmetries of the square, plus a shift); for every corner, the
// vertex's valence and the patches around it.
//
// Frames follow OpenSubdiv's ptex convention: quad corners 0,1,2,3 sit at (0,0), (1,0), (1,1),
// (0,1); edge 0 is v=0 (corner 0 to 1), edge 1 u=1, edge 2 v=1, edge 3 u=0.
#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace bubble {

// p' = m * p + t on the unit-square frames; vectors (velocity components) map by m alone.
struct FrameTransform {
    glm::imat2x2 m{1};
    glm::ivec2 t{0};

    glm::dvec2 point(glm::dvec2 p) const { return glm::dmat2(m) * p + glm::dvec2(t); }
    glm::dvec2 vector(glm::dvec2 v) const { return glm::dmat2(m) * v; }
    FrameTransform then(const FrameTransform& next) const; // next applied after this
    FrameTransform inverse() const;
    bool isIdentity() const { return m == glm::imat2x2(1) && t == glm::ivec2(0); }
    bool operator==(const FrameTransform&) const = default;
};

struct PatchEdge {
    int neighbour = -1; // -1: a boundary edge (a wall for the flow)
    int neighbour_edge = -1;
    FrameTransform to_neighbour;
    bool boundary() const { return neighbour < 0; }
};

struct PatchCorner {
    uint32_t vertex = 0;
    int valence = 0;       // faces around the vertex
    bool boundary = false; // the vertex lies on the surface's boundary
    // Patches around the vertex in order, starting with this one (for a
    // boundary vertex: from one boundary edge to the other), with the corner index in each.
    std::vector<std::pair<int, int>> ring;
};

struct PatchAtlas {
    std::vector<std::array<PatchEdge, 4>> edges;
    std::vector<std::array<PatchCorner, 4>> corners;
    int boundary_edges = 0;
    int patchCount() const { return int(edges.size()); }
};

// `quads` must form an oriented manifold (LimitSurface checks that).
PatchAtlas buildPatchAtlas(const std::vector<std::array<uint32_t, 4>>& quads);

// The corner of the unit square at quad corner k, and edge k's direction and outward normal.
glm::ivec2 patchCornerUv(int k);

} // namespace bubble
