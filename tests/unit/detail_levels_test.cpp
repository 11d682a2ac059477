// The film's levels of detail (render/detail_levels.h) on a sphere made of six patches, where
// the chord error has a closed form: which level a view takes, and the patch culling that keeps
// every triangle facing (or facing away from) the eye; and the triangles the sun's highlight
// can reach (render/highlight_reach.h).
#include "render/detail_levels.h"
#include "render/highlight_reach.h"

#include "common/render.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

namespace bubble {
namespace {

constexpr uint32_t kPatches = 6, kQuads = 16;

// A cube's faces blown onto the unit sphere, counter-clockwise seen from outside.
std::vector<glm::vec3> spherePatches() {
    const glm::mat4 turns[kPatches] = {glm::mat4(1.0f),
                                       glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {1, 0, 0}),
                                       glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), {1, 0, 0}),
                                       glm::rotate(glm::mat4(1.0f), glm::radians(180.0f), {1, 0, 0}),
                                       glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), {0, 1, 0}),
                                       glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), {0, 1, 0})};
    std::vector<glm::vec3> vertices;
    for (const glm::mat4& turn : turns)
        for (uint32_t j = 0; j <= kQuads; ++j)
            for (uint32_t i = 0; i <= kQuads; ++i) {
                const glm::vec3 on_face(2.0f * i / kQuads - 1.0f, 2.0f * j / kQuads - 1.0f, 1.0f);
                vertices.push_back(glm::vec3(turn * glm::vec4(glm::normalize(on_face), 1.0f)));
            }
    return vertices;
}

TEST(DetailLevels, CoarserLevelsStrayAsChordsOfTheSphere) {
    const DetailLevels d = buildDetailLevels(spherePatches(), kPatches, kQuads);
    ASSERT_EQ(d.levels.size(), 9u); // 16, 13, 10, 8, 6, 5, 4, 3 and 2 quads a side
    for (size_t k = 0; k < d.levels.size(); ++k) {
        const std::vector<uint32_t>& lines = d.levels[k].lines;
        const uint32_t quads = uint32_t(lines.size()) - 1;
        if (k > 0) EXPECT_LT(quads, d.levels[k - 1].lines.size() - 1);
        EXPECT_EQ(lines.front(), 0u);
        uint32_t widest = 0;
        for (uint32_t q = 0; q < quads; ++q) {
            EXPECT_LT(lines[q], lines[q + 1]);
            EXPECT_EQ(lines[q] + lines[quads - q], kQuads) << "the same lines from either end: no cracks";
            widest = std::max(widest, lines[q + 1] - lines[q]);
        }
        EXPECT_LE(widest, (kQuads + quads - 1) / quads + 1);
        EXPECT_EQ(d.levels[k].index_count, kPatches * quads * quads * 6);
        for (uint32_t p = 0; p < kPatches; ++p) {
            if (k == 0) {
                EXPECT_EQ(d.levels[k].patch_error[p], 0.0f);
                continue;
            }
            // A chord of angle a lies 1 - cos(a / 2) inside the unit sphere at its middle; a
            // triangle's sides and diagonal span up to about sqrt(2) of the widest quads of the
            // face's 90 degrees.
            const double angle = 0.5 * M_PI / quads, widest_angle = 0.5 * M_PI * widest / kQuads;
            EXPECT_GT(d.levels[k].patch_error[p], 1.0 - std::cos(0.5 * angle)) << "level " << k;
            EXPECT_LT(d.levels[k].patch_error[p], 1.0 - std::cos(0.5 * 1.6 * std::sqrt(2.0) * widest_angle)) << "level " << k;
        }
    }
    // Each patch's bounds hold its vertices, and not much more (a face spans 90 degrees).
    const std::vector<glm::vec3> vertices = spherePatches();
    const uint32_t per_patch = (kQuads + 1) * (kQuads + 1);
    for (uint32_t p = 0; p < kPatches; ++p) {
        const glm::vec4 b = d.patch_bounds[p];
        for (uint32_t k = 0; k < per_patch; ++k) EXPECT_LE(glm::length(vertices[p * per_patch + k] - glm::vec3(b)), b.w * 1.0001f);
        EXPECT_LT(b.w, std::sqrt(2.0f) * std::sin(float(M_PI) / 4.0f) * 1.01f);
    }
}

TEST(DetailLevels, TheViewTakesTheCoarsestLevelWithinTheError) {
    const DetailLevels d = buildDetailLevels(spherePatches(), kPatches, kQuads);
    const float pixels_per_unit = 1000.0f;
    uint32_t previous = 0;
    for (float distance : {2.0f, 5.0f, 20.0f, 80.0f, 400.0f}) {
        const glm::vec3 eye(0.0f, 0.0f, distance);
        const uint32_t level = chooseDetailLevel(d, eye, pixels_per_unit, 1.0f);
        EXPECT_GE(level, previous) << "farther away, never finer";
        previous = level;
        // Within the error everywhere, and the next level would not be.
        for (uint32_t p = 0; p < kPatches; ++p) {
            const float nearest = glm::length(glm::vec3(d.patch_bounds[p]) - eye) - d.patch_bounds[p].w;
            EXPECT_LE(d.levels[level].patch_error[p] * pixels_per_unit / nearest, 1.0f);
        }
        if (level + 1 < d.levels.size()) {
            float worst = 0.0f;
            for (uint32_t p = 0; p < kPatches; ++p)
                worst = std::max(worst, d.levels[level + 1].patch_error[p] * pixels_per_unit /
                                            (glm::length(glm::vec3(d.patch_bounds[p]) - eye) - d.patch_bounds[p].w));
            EXPECT_GT(worst, 1.0f);
        }
    }
    EXPECT_EQ(chooseDetailLevel(d, {0, 0, 2}, pixels_per_unit, 1.0f), 0u);
    EXPECT_EQ(chooseDetailLevel(d, {0, 0, 400}, pixels_per_unit, 1.0f), d.levels.size() - 1);
    EXPECT_EQ(chooseDetailLevel(d, {0, 0, 400}, pixels_per_unit, 0.0f), 0u) << "0 turns it off";
    EXPECT_EQ(chooseDetailLevel(d, {0, 0, 0}, pixels_per_unit, 1e6f), 0u) << "inside the bounds";
}

TEST(DetailLevels, EachSideDrawsThePatchesHoldingItsTriangles) {
    const std::vector<glm::vec3> vertices = spherePatches();
    const DetailLevels d = buildDetailLevels(vertices, kPatches, kQuads);
    const glm::vec3 eye(0.2f, 0.3f, 3.0f); // beyond the +z face (patch 0); -z is patch 3
    for (uint32_t level = 0; level < d.levels.size(); ++level)
        for (bool towards : {true, false}) {
            const FacingRanges facing = facingRanges(d, level, vertices, eye);
            const std::vector<IndexRange>& ranges = towards ? facing.towards : facing.away;
            auto drawn = [&](uint32_t k) {
                for (const IndexRange& r : ranges)
                    if (k >= r.first && k < r.first + r.count) return true;
                return false;
            };
            const DetailLevels::Level& l = d.levels[level];
            uint32_t count = 0;
            for (const IndexRange& r : ranges) count += r.count;
            EXPECT_EQ(count, 5 * l.index_count / kPatches) << "all patches but the opposite face";
            EXPECT_EQ(drawn(l.first_index + 3 * l.index_count / kPatches), !towards) << "the -z face";
            EXPECT_EQ(drawn(l.first_index), towards) << "the +z face";
            for (uint32_t k = l.first_index; k < l.first_index + l.index_count; k += 3) {
                const glm::vec3 a = vertices[d.indices[k]], b = vertices[d.indices[k + 1]], c = vertices[d.indices[k + 2]];
                const float facing = glm::dot(glm::cross(b - a, c - a), eye - a);
                if (towards ? facing > 0 : facing < 0) EXPECT_TRUE(drawn(k)) << "triangle " << k;
            }
        }
}

// Every point of every triangle, shaded as bubble.frag does (normal and position interpolated
// across the triangle, the mirror direction from them), where the lobe passes the cut lies in
// a triangle the reach lists for that side; and the lists hold a small part of the triangles.
TEST(HighlightReach, ListsEveryTriangleWhereTheLobeShows) {
    const std::vector<glm::vec3> vertices = spherePatches();
    std::vector<glm::vec3> normals;
    for (const glm::vec3& v : vertices) normals.push_back(glm::normalize(v));
    const DetailLevels d = buildDetailLevels(vertices, kPatches, kQuads);
    const glm::vec3 eye(0.3f, 0.4f, 3.5f), sun = glm::normalize(glm::vec3(0.4f, 0.75f, 0.55f));
    const float sun_radiance = 5.0f;
    for (uint32_t level : {0u, 3u, 8u}) {
        const LitTriangles lit = litTriangles(d, level, vertices, normals, eye, sun, sun_radiance);
        auto listed = [](const std::vector<uint32_t>& side, const uint32_t* corners) {
            for (size_t k = 0; k < side.size(); k += 3)
                if (std::equal(corners, corners + 3, side.begin() + ptrdiff_t(k))) return true;
            return false;
        };
        const DetailLevels::Level& l = d.levels[level];
        size_t shown[2] = {0, 0};
        constexpr int kSteps = 12;
        for (uint32_t k = l.first_index; k < l.first_index + l.index_count; k += 3) {
            const uint32_t* corners = &d.indices[k];
            bool lobe_on[2] = {false, false};
            for (int a = 0; a <= kSteps; ++a)
                for (int b = 0; a + b <= kSteps; ++b) {
                    const float wa = float(a) / kSteps, wb = float(b) / kSteps, wc = 1.0f - wa - wb;
                    const glm::vec3 position = wa * vertices[corners[0]] + wb * vertices[corners[1]] + wc * vertices[corners[2]];
                    const glm::vec3 normal = glm::normalize(wa * normals[corners[0]] + wb * normals[corners[1]] + wc * normals[corners[2]]);
                    const glm::vec3 view = glm::normalize(eye - position);
                    for (int side = 0; side < 2; ++side) {
                        const glm::vec3 mirror = glm::reflect(-view, side == 0 ? normal : -normal);
                        const float lobe = gpu::kHighlightExponent * sun_radiance *
                                           std::pow(std::max(glm::dot(mirror, sun), 0.0f), gpu::kHighlightExponent);
                        lobe_on[side] = lobe_on[side] || lobe > gpu::kHighlightCut;
                    }
                }
            for (int side = 0; side < 2; ++side) {
                if (!lobe_on[side]) continue;
                ++shown[side];
                EXPECT_TRUE(listed(side == 0 ? lit.near : lit.far, corners)) << "level " << level << ", side " << side << ", triangle " << k;
            }
        }
        const size_t triangles = l.index_count / 3;
        EXPECT_GT(shown[0], 0u) << "the near side shows the highlight at level " << level;
        EXPECT_GT(shown[1], 0u) << "the far side shows the highlight at level " << level;
        // The reach is conservative, not wasteful: a few times the triangles that show it, where
        // they are small (at the coarsest level a triangle spans 45 degrees of the sphere).
        for (int side = 0; side < 2; ++side) {
            const size_t listed_count = (side == 0 ? lit.near : lit.far).size() / 3;
            std::printf("level %u side %d: %zu of %zu triangles show the lobe, %zu listed\n", level, side, shown[side], triangles,
                        listed_count);
            if (level == 8) continue;
            EXPECT_LE(listed_count, 6 * shown[side] + 8);
            EXPECT_LT(listed_count, triangles / 6);
        }
    }
    EXPECT_TRUE(litTriangles(d, 0, vertices, normals, eye, sun, 0.0f).near.empty()); // no sun, no highlight
}

TEST(DetailLevels, PatchRangesCutFacingRangesToOneFilm) {
    const DetailLevels d = buildDetailLevels(spherePatches(), kPatches, kQuads);
    const uint32_t level = 1;
    const DetailLevels::Level& l = d.levels[level];
    const uint32_t per_patch = l.index_count / kPatches;
    const std::vector<IndexRange> all = {{l.first_index, l.index_count}};
    // Patches 2 to 4 of one run of all six; a run of patches 0-1 and 3-5 cut to 1-3: 1 and 3.
    const std::vector<IndexRange> middle = patchRanges(d, level, all, 2, 5);
    ASSERT_EQ(middle.size(), 1u);
    EXPECT_EQ(middle[0].first, l.first_index + 2 * per_patch);
    EXPECT_EQ(middle[0].count, 3 * per_patch);
    const std::vector<IndexRange> split = {{l.first_index, 2 * per_patch}, {l.first_index + 3 * per_patch, 3 * per_patch}};
    const std::vector<IndexRange> cut = patchRanges(d, level, split, 1, 4);
    ASSERT_EQ(cut.size(), 2u);
    EXPECT_EQ(cut[0].first, l.first_index + per_patch);
    EXPECT_EQ(cut[0].count, per_patch);
    EXPECT_EQ(cut[1].first, l.first_index + 3 * per_patch);
    EXPECT_EQ(cut[1].count, per_patch);
    EXPECT_TRUE(patchRanges(d, level, split, 2, 3).empty());
}

} // namespace
} // namespace bubble
