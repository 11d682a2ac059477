#pragma once
// The limit surface tessellated once for export: (t + 1)^2 vertices a patch with normals and
// texture coordinates into the thickness atlas. Along patch edges the two patches' vertices
// are welded: the same position and normal, so the mesh is watertight and smooth there; they
// stay two vertices only because each patch's texture coordinates point into its own tile.
#include "export/thickness_atlas.h"
#include "subdiv/limit_surface.h"

#include <glm/glm.hpp>

#include <vector>

namespace bubble {

namespace vk {
class Context;
}

struct FilmMesh {
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::vec2> uvs;
    std::vector<uint32_t> indices; // triangles
    size_t distinct_positions = 0; // vertices once welded across patch edges
};

FilmMesh tessellateFilm(vk::Context& context, const LimitSurface& surface, uint32_t tessellation, const AtlasLayout& atlas);

// Unit normals of (t + 1)^2 limit points a patch; where the tangents degenerate (a corner at a
// high-valence vertex), the normal of the tessellation around the point.
std::vector<glm::dvec3> limitNormals(const std::vector<LimitPoint>& points, int tessellation);

// Evaluates (t + 1)^2 points a patch on the GPU, patch after patch, rows of u.
std::vector<LimitPoint> tessellatedLimitPoints(vk::Context& context, const LimitSurface& surface, int tessellation);

} // namespace bubble
