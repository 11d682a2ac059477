#pragma once
// Where the sun's highlight can show on the film: the triangles whose mirror directions come
// within the lobe's reach of the sun, seen from the eye. The film's passes then leave the
// highlight out and a pass of its own per side adds it over those triangles alone: in the
// film's passes its table look-up would run wherever the film is drawn, while the lobe
// (render.h: 400 dot(r, sun)^400 times the sun's radiance, cut below kHighlightCut) covers a
// few dozen triangles.
#include "render/detail_levels.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace bubble {

// The triangles of `level` (three indices each, as DetailLevels holds them) the lobe can reach
// on the film's near side (the normals as given) and on its far side (seen from within: the
// normals turned over). Conservative: a pixel's mirror direction, from its interpolated normal
// and position, lies within twice the triangle's normals' spread plus its view directions'
// spread of a corner's.
struct LitTriangles {
    std::vector<uint32_t> near, far;
};
LitTriangles litTriangles(const DetailLevels& levels, uint32_t level, const std::vector<glm::vec3>& vertices,
                          const std::vector<glm::vec3>& normals, glm::vec3 eye, glm::vec3 sun_direction, float sun_radiance);

} // namespace bubble
