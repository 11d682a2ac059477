#pragma once
// Levels of detail of the tessellated film: each level draws some of the grid lines of each
// patch's (t + 1) x (t + 1) grid (about a fifth fewer a side than the level before, placed the
// same from either end), so all levels share the vertices and one index buffer, and a frame
// draws every patch at one level (no cracks between patches). Fewer triangles matter where the
// rasteriser is the cost (CPU drivers): the default bubble's 54 patches at 16 x 16 quads, both
// sides, are 55,000 triangles a frame, and small triangles shade many pixels they do not cover.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace bubble {

struct DetailLevels {
    uint32_t tessellation = 0; // quads per patch side at level 0
    struct Level {
        std::vector<uint32_t> lines; // the level 0 grid lines its quads' corners lie on, quads + 1 of them
        uint32_t first_index; // into indices
        uint32_t index_count;
        std::vector<float> patch_error; // per patch: the farthest its triangles lie from level 0's vertices (world units)
    };
    std::vector<Level> levels;     // finest first
    std::vector<uint32_t> indices; // every level's triangles, one after the other
    std::vector<glm::vec4> patch_bounds; // per patch: a sphere holding its vertices (centre, radius)
};

// The levels of `patches` patches of t x t quads whose vertices are `vertices` (patch-major,
// row-major within a patch): t quads a side, then about 0.8 times as many each level, down to 2.
DetailLevels buildDetailLevels(const std::vector<glm::vec3>& vertices, uint32_t patches, uint32_t t);

// The coarsest level whose triangles stray at most `max_error_px` pixels on screen from level
// 0's, seen from `eye` with `pixels_per_unit` pixels per world unit at unit distance (the
// image's height over 2 tan(fov_y / 2)); 0 where the eye is inside a patch's bounds or
// max_error_px is 0.
uint32_t chooseDetailLevel(const DetailLevels& levels, glm::vec3 eye, float pixels_per_unit, float max_error_px);

// The index ranges (first, count) of `level` that hold every triangle facing `eye` (towards:
// counter-clockwise as seen from it) and every one facing away, in runs of whole patches: the
// film's near and far sides each draw only the patches that have such triangles, about half of
// them on a round bubble, and nothing the rasterizer would have kept is left out (triangles
// seen within a small angle of edge-on count as both). One pass over the triangles for both.
struct IndexRange {
    uint32_t first, count;
};
struct FacingRanges {
    std::vector<IndexRange> towards, away;
};
FacingRanges facingRanges(const DetailLevels& levels, uint32_t level, const std::vector<glm::vec3>& vertices, glm::vec3 eye);

// The parts of `ranges` (of `level`) on patches first to end: one film's, of a scene of several.
std::vector<IndexRange> patchRanges(const DetailLevels& levels, uint32_t level, const std::vector<IndexRange>& ranges,
                                    uint32_t first_patch, uint32_t patch_end);

} // namespace bubble
