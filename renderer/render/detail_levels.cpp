#include "render/detail_levels.h"

#include <algorithm>
#include <cmath>

namespace bubble {

// The grid lines of a level of `quads` quads a side on level 0's t: round(k t / quads), made
// symmetric (line quads - k at t minus line k's), so a patch edge has the same vertices whichever
// way its two patches run along it, and the levels stay free of cracks.
std::vector<uint32_t> levelLines(uint32_t t, uint32_t quads) {
    std::vector<uint32_t> lines(quads + 1);
    for (uint32_t k = 0; 2 * k <= quads; ++k) {
        lines[k] = uint32_t(std::lround(double(k) * t / quads));
        lines[quads - k] = t - lines[k];
    }
    return lines;
}

DetailLevels buildDetailLevels(const std::vector<glm::vec3>& vertices, uint32_t patches, uint32_t t) {
    DetailLevels d;
    d.tessellation = t;
    const uint32_t side = t + 1;
    auto vertex = [&](uint32_t p, uint32_t i, uint32_t j) { return vertices[size_t(p) * side * side + j * side + i]; };
    // A fifth fewer quads a side from level to level, down to 2: the levels of a round bubble's
    // view differ by about a third of their triangles, where halving left the coarsest level
    // that fits the error with twice the triangles it needed.
    std::vector<uint32_t> counts{t};
    while (counts.back() > 2) counts.push_back(std::max(2u, std::min(counts.back() - 1, uint32_t(std::lround(counts.back() * 0.8)))));
    for (uint32_t quads : counts) {
        DetailLevels::Level level{levelLines(t, quads), uint32_t(d.indices.size()), 0, std::vector<float>(patches, 0.0f)};
        const std::vector<uint32_t>& at = level.lines;
        for (uint32_t p = 0; p < patches; ++p) {
            for (uint32_t j = 0; j < quads; ++j)
                for (uint32_t i = 0; i < quads; ++i) {
                    const uint32_t base = p * side * side;
                    const uint32_t a = base + at[j] * side + at[i], b = base + at[j] * side + at[i + 1],
                                   c = base + at[j + 1] * side + at[i + 1], d_ = base + at[j + 1] * side + at[i];
                    d.indices.insert(d.indices.end(), {a, b, c, a, c, d_});
                }
            // Level 0's vertices against the triangles (a, b, c) and (a, c, d) of their quad.
            float error = 0.0f;
            uint32_t qj = 0;
            for (uint32_t j = 0; j <= t && quads < t; ++j) {
                while (qj + 1 < quads && at[qj + 1] <= j) ++qj;
                uint32_t qi = 0;
                for (uint32_t i = 0; i <= t; ++i) {
                    while (qi + 1 < quads && at[qi + 1] <= i) ++qi;
                    const float u = float(i - at[qi]) / float(at[qi + 1] - at[qi]), v = float(j - at[qj]) / float(at[qj + 1] - at[qj]);
                    const glm::vec3 a = vertex(p, at[qi], at[qj]), b = vertex(p, at[qi + 1], at[qj]),
                                    c = vertex(p, at[qi + 1], at[qj + 1]), dv = vertex(p, at[qi], at[qj + 1]);
                    const glm::vec3 on = u >= v ? a + u * (b - a) + v * (c - b) : a + v * (dv - a) + u * (c - dv);
                    error = std::max(error, glm::length(on - vertex(p, i, j)));
                }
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

std::vector<IndexRange> patchRanges(const DetailLevels& d, uint32_t level, const std::vector<IndexRange>& ranges,
                                    uint32_t first_patch, uint32_t patch_end) {
    const DetailLevels::Level& l = d.levels[level];
    const uint32_t patches = uint32_t(d.patch_bounds.size());
    const uint32_t per_patch = patches > 0 ? l.index_count / patches : 0;
    const uint32_t low = l.first_index + first_patch * per_patch, high = l.first_index + std::min(patch_end, patches) * per_patch;
    std::vector<IndexRange> out;
    for (const IndexRange& r : ranges) {
        const uint32_t first = std::max(r.first, low), end = std::min(r.first + r.count, high);
        if (first < end) out.push_back({first, end - first});
    }
    return out;
}

} // namespace bubble
