#include "render/detail_levels.h"

#include <algorithm>

namespace bubble {

DetailLevels buildDetailLevels(const std::vector<glm::vec3>& vertices, uint32_t patches, uint32_t t) {
    DetailLevels d;
    d.tessellation = t;
    const uint32_t side = t + 1;
    auto vertex = [&](uint32_t p, uint32_t i, uint32_t j) { return vertices[size_t(p) * side * side + j * side + i]; };
    for (uint32_t step = 1; step == 1 || (t % step == 0 && t / step >= 2); step *= 2) {
        DetailLevels::Level level{step, uint32_t(d.indices.size()), 0, std::vector<float>(patches, 0.0f)};
        const uint32_t quads = t / step;
        for (uint32_t p = 0; p < patches; ++p) {
            for (uint32_t j = 0; j < quads; ++j)
                for (uint32_t i = 0; i < quads; ++i) {
                    const uint32_t a = p * side * side + j * step * side + i * step, b = a + step, c = a + step * side + step,
                                   d_ = a + step * side;
                    d.indices.insert(d.indices.end(), {a, b, c, a, c, d_});
                }
            // Level 0's vertices against the triangles (a, b, c) and (a, c, d) of their quad.
            float error = 0.0f;
            for (uint32_t j = 0; j <= t && step > 1; ++j)
                for (uint32_t i = 0; i <= t; ++i) {
                    const uint32_t qi = std::min(i / step, quads - 1), qj = std::min(j / step, quads - 1);
                    const float u = float(i - qi * step) / float(step), v = float(j - qj * step) / float(step);
                    const glm::vec3 a = vertex(p, qi * step, qj * step), b = vertex(p, qi * step + step, qj * step),
                                    c = vertex(p, qi * step + step, qj * step + step), dv = vertex(p, qi * step, qj * step + step);
                    const glm::vec3 on = u >= v ? a + u * (b - a) + v * (c - b) : a + v * (dv - a) + u * (c - dv);
                    error = std::max(error, glm::length(on - vertex(p, i, j)));
                }
            level.patch_error[p] = error;
        }
        level.index_count = uint32_t(d.indices.size()) - level.first_index;
        d.levels.push_back(std::move(level));
    }
    for (uint32_t p = 0; p < patches; ++p) {
        glm::vec3 centre(0.0f);
        for (uint32_t k = 0; k < side * side; ++k) centre += vertices[size_t(p) * side * side + k];
        centre /= float(side * side);
        float radius = 0.0f;
        for (uint32_t k = 0; k < side * side; ++k) radius = std::max(radius, glm::length(vertices[size_t(p) * side * side + k] - centre));
        d.patch_bounds.push_back(glm::vec4(centre, radius));
    }
    return d;
}

uint32_t chooseDetailLevel(const DetailLevels& d, glm::vec3 eye, float pixels_per_unit, float max_error_px) {
    if (max_error_px <= 0.0f) return 0;
    // The nearest a patch's points can be: its error covers that many pixels at most.
    std::vector<float> nearest(d.patch_bounds.size());
    for (size_t p = 0; p < nearest.size(); ++p) {
        nearest[p] = glm::length(glm::vec3(d.patch_bounds[p]) - eye) - d.patch_bounds[p].w;
        if (nearest[p] <= 0.0f) return 0;
    }
    for (size_t k = d.levels.size(); k-- > 1;) {
        bool fine_enough = true;
        for (size_t p = 0; p < nearest.size() && fine_enough; ++p)
            fine_enough = d.levels[k].patch_error[p] * pixels_per_unit / nearest[p] <= max_error_px;
        if (fine_enough) return uint32_t(k);
    }
    return 0;
}

FacingRanges facingRanges(const DetailLevels& d, uint32_t level, const std::vector<glm::vec3>& vertices, glm::vec3 eye) {
    const DetailLevels::Level& l = d.levels[level];
    const uint32_t patches = uint32_t(d.patch_bounds.size());
    const uint32_t per_patch = patches > 0 ? l.index_count / patches : 0;
    FacingRanges ranges;
    auto add = [&](std::vector<IndexRange>& side, uint32_t first) {
        if (!side.empty() && side.back().first + side.back().count == first) side.back().count += per_patch;
        else side.push_back({first, per_patch});
    };
    for (uint32_t p = 0; p < patches; ++p) {
        const uint32_t first = l.first_index + p * per_patch;
        bool towards = false, away = false;
        for (uint32_t k = first; k < first + per_patch && !(towards && away); k += 3) {
            const glm::vec3 a = vertices[d.indices[k]], b = vertices[d.indices[k + 1]], c = vertices[d.indices[k + 2]];
            const glm::vec3 n = glm::cross(b - a, c - a), to_eye = eye - a;
            const float facing = glm::dot(n, to_eye), edge_on = 1e-3f * glm::length(n) * glm::length(to_eye);
            towards = towards || facing >= -edge_on;
            away = away || facing <= edge_on;
        }
        if (towards) add(ranges.towards, first);
        if (away) add(ranges.away, first);
    }
    return ranges;
}

} // namespace bubble
