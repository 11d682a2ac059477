#include "subdiv/patch_atlas.h"

#include <algorithm>
#include <stdexcept>
#include <unordered_map>

namespace bubble {

namespace {

constexpr glm::ivec2 kCorners[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
constexpr glm::ivec2 kOutward[4] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}};

glm::imat2x2 transposed(const glm::imat2x2& m) { return glm::imat2x2(m[0][0], m[1][0], m[0][1], m[1][1]); }

glm::ivec2 edgeDirection(int k) { return kCorners[(k + 1) % 4] - kCorners[k]; }

// Crossing edge k of one patch into edge m of its neighbour (which runs the other way): the
// edge direction maps to minus the neighbour's, the outward normal to minus the neighbour's
// (outward from here is inward there), and corner k lands on the neighbour's corner m+1.
FrameTransform acrossEdge(int k, int m) {
    const glm::imat2x2 from(edgeDirection(k), kOutward[k]);              // columns
    const glm::imat2x2 to(-edgeDirection(m), -kOutward[m]);
    const glm::imat2x2 from_inverse = transposed(from);              // orthonormal
    FrameTransform f;
    f.m = to * from_inverse;
    f.t = kCorners[(m + 1) % 4] - f.m * kCorners[k];
    return f;
}

} // namespace

glm::ivec2 patchCornerUv(int k) { return kCorners[k & 3]; }

FrameTransform FrameTransform::then(const FrameTransform& next) const {
    return {next.m * m, next.m * t + next.t};
}

FrameTransform FrameTransform::inverse() const {
    const glm::imat2x2 mi = transposed(m); // signed permutations are orthogonal
    return {mi, -(mi * t)};
}

PatchAtlas buildPatchAtlas(const std::vector<std::array<uint32_t, 4>>& quads) {
    PatchAtlas atlas;
    atlas.edges.resize(quads.size());
    atlas.corners.resize(quads.size());
    // Directed edge (a -> b) to (patch, edge index).
    std::unordered_map<uint64_t, std::pair<int, int>> directed;
    auto key = [](uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; };
    for (int p = 0; p < int(quads.size()); ++p)
        for (int k = 0; k < 4; ++k)
            if (!directed.emplace(key(quads[p][k], quads[p][(k + 1) % 4]), std::pair{p, k}).second)
                throw std::invalid_argument("buildPatchAtlas: the cage is not an oriented manifold");
    for (int p = 0; p < int(quads.size()); ++p)
        for (int k = 0; k < 4; ++k) {
            PatchEdge& e = atlas.edges[p][k];
            const auto twin = directed.find(key(quads[p][(k + 1) % 4], quads[p][k]));
            if (twin == directed.end()) {
                ++atlas.boundary_edges;
                continue;
            }
            e.neighbour = twin->second.first;
            e.neighbour_edge = twin->second.second;
            e.to_neighbour = acrossEdge(k, e.neighbour_edge);
        }

    // Rings: from (patch, corner k), crossing edge k leads to the neighbour where the vertex is
    // corner m+1; crossing edge k-1 goes the other way round.
    auto forward = [&](std::pair<int, int> at) -> std::pair<int, int> {
        const PatchEdge& e = atlas.edges[at.first][at.second];
        if (e.boundary()) return {-1, -1};
        return {e.neighbour, (e.neighbour_edge + 1) % 4};
    };
    auto backward = [&](std::pair<int, int> at) -> std::pair<int, int> {
        const PatchEdge& e = atlas.edges[at.first][(at.second + 3) % 4];
        if (e.boundary()) return {-1, -1};
        return {e.neighbour, e.neighbour_edge};
    };
    for (int p = 0; p < int(quads.size()); ++p)
        for (int k = 0; k < 4; ++k) {
            PatchCorner& c = atlas.corners[p][k];
            c.vertex = quads[p][k];
            std::pair<int, int> start{p, k};
            // On a boundary, start at the patch whose edge k-1 is the boundary.
            for (auto at = backward(start); at.first >= 0 && at != std::pair{p, k}; at = backward(at)) start = at;
            c.boundary = backward(start).first < 0;
            c.ring.clear();
            for (auto at = start; at.first >= 0;) {
                c.ring.push_back(at);
                at = forward(at);
                if (at == start) break;
                if (c.ring.size() > quads.size() * 4) throw std::logic_error("buildPatchAtlas: ring does not close");
            }
            // Rotate so the ring starts with this patch when the vertex is interior.
            if (!c.boundary)
                for (size_t i = 0; i < c.ring.size(); ++i)
                    if (c.ring[i] == std::pair{p, k}) {
                        std::rotate(c.ring.begin(), c.ring.begin() + long(i), c.ring.end());
                        break;
                    }
            c.valence = int(c.ring.size());
        }
    return atlas;
}

} // namespace bubble
