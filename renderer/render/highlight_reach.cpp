#include "render/highlight_reach.h"

#include "common/render.h"

#include <algorithm>
#include <cmath>

namespace bubble {

namespace {

// An upper bound of the angle between unit vectors from their chord c: 2 asin(c / 2) <= 1.05 c
// up to c = 1 (60 degrees), without a transcendental per pair.
float angleBound(glm::vec3 a, glm::vec3 b) {
    const float chord = glm::length(a - b);
    return chord < 1.0f ? 1.05f * chord : float(M_PI);
}

// How far from the sun (radians) a mirror direction may point and still show the lobe above
// the cut (400 L d^400 > cut where d > (cut / (400 L))^(1/400)); negative where the sun is too
// faint to show anywhere.
float highlightReach(float sun_radiance) {
    const float peak = gpu::kHighlightExponent * sun_radiance;
    if (!(peak > gpu::kHighlightCut)) return -1.0f;
    return std::acos(std::pow(gpu::kHighlightCut / peak, 1.0f / gpu::kHighlightExponent));
}

} // namespace

LitTriangles litTriangles(const DetailLevels& d, uint32_t level, const std::vector<glm::vec3>& vertices,
                          const std::vector<glm::vec3>& normals, glm::vec3 eye, glm::vec3 sun_direction, float sun_radiance) {
    LitTriangles lit;
    const float reach = highlightReach(sun_radiance);
    if (reach < 0.0f) return lit;
    const glm::vec3 sun = glm::normalize(sun_direction);
    const DetailLevels::Level& l = d.levels[level];
    for (uint32_t k = l.first_index; k + 2 < l.first_index + l.index_count; k += 3) {
        const uint32_t corner[3] = {d.indices[k], d.indices[k + 1], d.indices[k + 2]};
        glm::vec3 n[3], view[3];
        for (int c = 0; c < 3; ++c) {
            n[c] = normals[corner[c]];
            view[c] = glm::normalize(eye - vertices[corner[c]]);
        }
        float normal_spread = 0.0f, view_spread = 0.0f;
        for (int a = 0; a < 3; ++a) {
            normal_spread = std::max(normal_spread, angleBound(n[a], n[(a + 1) % 3]));
            view_spread = std::max(view_spread, angleBound(view[a], view[(a + 1) % 3]));
        }
        const float within = reach + 2.0f * normal_spread + view_spread;
        const float threshold = within < float(M_PI) ? std::cos(within) : -1.0f;
        for (const float turn : {1.0f, -1.0f}) { // the near side, then the far side's inside
            float closest = -1.0f; // the largest cosine to the sun of a corner's mirror direction
            for (int c = 0; c < 3; ++c) closest = std::max(closest, glm::dot(glm::reflect(-view[c], turn * n[c]), sun));
            if (closest >= threshold) {
                std::vector<uint32_t>& side = turn > 0.0f ? lit.near : lit.far;
                side.insert(side.end(), corner, corner + 3);
            }
        }
    }
    return lit;
}

} // namespace bubble
