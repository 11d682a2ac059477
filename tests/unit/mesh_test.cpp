// Base meshes and the patch atlas: counts and Euler characteristic of every scene, welding,
// quad recovery under different exporters' triangulations, atlas consistency, and a limit
// surface that is continuous across every patch edge when mapped through the atlas.
#include "scene/input_error.h"
#include "subdiv/subdivision_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <cmath>
#include <map>
#include <set>

namespace bubble {
namespace {

std::string scene(const char* name) { return std::string(BUBBLE_SCENES_DIR) + "/" + name; }

struct Expected {
    const char* file;
    size_t vertices, faces;
    int quads, triangles, ngons;
    bool refined;
    int patches, boundary_edges, extraordinary, components, euler;
};

class SceneCounts : public ::testing::TestWithParam<Expected> {};

TEST_P(SceneCounts, MatchTheirConstruction) {
    const Expected e = GetParam();
    const SubdivisionSurface s = loadSubdivisionSurface(scene(e.file));
    EXPECT_EQ(s.base.positions.size(), e.vertices);
    EXPECT_EQ(s.base.faces.size(), e.faces);
    EXPECT_EQ(s.base.quads, e.quads);
    EXPECT_EQ(s.base.triangles, e.triangles);
    EXPECT_EQ(s.base.ngons, e.ngons);
    EXPECT_EQ(s.cage.refined, e.refined);
    EXPECT_EQ(s.limit.patchCount(), e.patches);
    EXPECT_EQ(s.topology.boundary_edges, e.boundary_edges);
    EXPECT_EQ(s.atlas.boundary_edges, e.boundary_edges);
    EXPECT_EQ(s.topology.non_manifold_edges, 0);
    EXPECT_EQ(s.topology.extraordinary_vertices, e.extraordinary);
    EXPECT_EQ(s.topology.components, e.components);
    EXPECT_EQ(s.topology.euler_characteristic, e.euler);
}

// cube: 8 corners of valence 3. bubble: a 3x3-split cube on the sphere: 6*9 quads, 56
// vertices, still 8 valence-3 corners. torus: 12x8, genus 1, all valence 4. icosahedron: 20
// triangles, refined into 60 quads around 12 valence-5 and 20 valence-3 face points. ring
// film: a disc (chi 1) with 8 boundary edges and 4 interior valence-3 vertices.
INSTANTIATE_TEST_SUITE_P(Scenes, SceneCounts,
                         ::testing::Values(Expected{"cube.gltf", 8, 6, 6, 0, 0, false, 6, 0, 8, 1, 2},
                                           Expected{"cube.glb", 8, 6, 6, 0, 0, false, 6, 0, 8, 1, 2},
                                           Expected{"bubble.gltf", 56, 54, 54, 0, 0, false, 54, 0, 8, 1, 2},
                                           Expected{"torus.gltf", 96, 96, 96, 0, 0, false, 96, 0, 0, 1, 0},
                                           Expected{"icosahedron.gltf", 12, 20, 0, 20, 0, true, 60, 0, 32, 1, 2},
                                           Expected{"ring_film.gltf", 17, 12, 12, 0, 0, false, 12, 8, 4, 1, 1}));

TEST(PatchAtlas, AdjacencyIsSymmetricAndTransformsInvert) {
    for (const char* name : {"cube.gltf", "torus.gltf", "icosahedron.gltf", "ring_film.gltf"}) {
        const SubdivisionSurface s = loadSubdivisionSurface(scene(name));
        for (int p = 0; p < s.atlas.patchCount(); ++p)
            for (int k = 0; k < 4; ++k) {
                const PatchEdge& e = s.atlas.edges[p][k];
                if (e.boundary()) continue;
                const PatchEdge& back = s.atlas.edges[e.neighbour][e.neighbour_edge];
                EXPECT_EQ(back.neighbour, p) << name;
                EXPECT_EQ(back.neighbour_edge, k) << name;
                EXPECT_TRUE(e.to_neighbour.then(back.to_neighbour).isIdentity()) << name;
                EXPECT_EQ(back.to_neighbour, e.to_neighbour.inverse()) << name;
                // Orientation-preserving: a rotation of the square (det = +1), as for a manifold.
                EXPECT_EQ(e.to_neighbour.m[0][0] * e.to_neighbour.m[1][1] - e.to_neighbour.m[0][1] * e.to_neighbour.m[1][0], 1);
                // The shared edge maps onto the neighbour's edge, endpoints swapped.
                const glm::dvec2 a = glm::dvec2(patchCornerUv(k)), b = glm::dvec2(patchCornerUv(k + 1));
                EXPECT_EQ(e.to_neighbour.point(a), glm::dvec2(patchCornerUv(e.neighbour_edge + 1)));
                EXPECT_EQ(e.to_neighbour.point(b), glm::dvec2(patchCornerUv(e.neighbour_edge)));
            }
    }
}

TEST(PatchAtlas, CornerRingsHaveTheVertexValence) {
    const SubdivisionSurface cube = loadSubdivisionSurface(scene("cube.gltf"));
    for (const auto& corners : cube.atlas.corners)
        for (const auto& c : corners) {
            EXPECT_EQ(c.valence, 3);
            EXPECT_FALSE(c.boundary);
            std::set<int> patches;
            for (auto [patch, corner] : c.ring) {
                patches.insert(patch);
                EXPECT_EQ(cube.cage.quads[patch][corner], c.vertex);
            }
            EXPECT_EQ(patches.size(), 3u);
        }
    const SubdivisionSurface torus = loadSubdivisionSurface(scene("torus.gltf"));
    for (const auto& corners : torus.atlas.corners)
        for (const auto& c : corners) EXPECT_EQ(c.valence, 4);
    const SubdivisionSurface film = loadSubdivisionSurface(scene("ring_film.gltf"));
    int boundary_corners = 0;
    for (const auto& corners : film.atlas.corners)
        for (const auto& c : corners)
            if (c.boundary) {
                ++boundary_corners;
                EXPECT_EQ(c.valence, 2); // each circle vertex joins two ring quads
            }
    EXPECT_EQ(boundary_corners, 16); // 8 ring quads x 2 outer corners
}

TEST(PatchAtlas, LimitSurfaceIsContinuousThroughTheAtlas) {
    for (const char* name : {"cube.gltf", "bubble.gltf", "torus.gltf", "icosahedron.gltf", "ring_film.gltf"}) {
        const SubdivisionSurface s = loadSubdivisionSurface(scene(name));
        double worst = 0;
        for (int p = 0; p < s.atlas.patchCount(); ++p)
            for (int k = 0; k < 4; ++k) {
                const PatchEdge& e = s.atlas.edges[p][k];
                if (e.boundary()) continue;
                for (double t : {0.0, 0.2, 0.5, 0.77, 1.0}) {
                    const glm::dvec2 uv = glm::mix(glm::dvec2(patchCornerUv(k)), glm::dvec2(patchCornerUv(k + 1)), t);
                    const glm::dvec2 there = e.to_neighbour.point(uv);
                    const LimitPoint a = s.limit.evaluate(p, uv.x, uv.y);
                    const LimitPoint b = s.limit.evaluate(e.neighbour, there.x, there.y);
                    worst = std::max(worst, glm::length(a.position - b.position));
                    // Tangent along the edge, mapped by the frame transform, agrees too.
                    const glm::dvec2 along = glm::dvec2(patchCornerUv(k + 1) - patchCornerUv(k));
                    const glm::dvec2 along_there = e.to_neighbour.vector(along);
                    const glm::dvec3 ta = along.x * a.du + along.y * a.dv;
                    const glm::dvec3 tb = along_there.x * b.du + along_there.y * b.dv;
                    EXPECT_LT(glm::length(ta - tb), 1e-6 * (1 + glm::length(ta))) << name << " patch " << p << " edge " << k;
                }
            }
        EXPECT_LT(worst, 1e-9) << name;
    }
}

TEST(LimitSurface, CubeCornersAreSymmetricAndInside) {
    const SubdivisionSurface s = loadSubdivisionSurface(scene("cube.gltf"));
    for (int p = 0; p < 6; ++p)
        for (int k = 0; k < 4; ++k) {
            const glm::dvec2 uv(patchCornerUv(k));
            const glm::dvec3 x = s.limit.evaluate(p, uv.x, uv.y).position;
            // A cube corner's limit point lies on the diagonal, inside the cage.
            EXPECT_NEAR(std::abs(x.x), std::abs(x.y), 1e-12);
            EXPECT_NEAR(std::abs(x.y), std::abs(x.z), 1e-12);
            EXPECT_LT(std::abs(x.x), 1.0);
        }
    // Normals point outwards (counter-clockwise faces).
    for (int p = 0; p < 6; ++p) {
        const LimitPoint c = s.limit.evaluate(p, 0.5, 0.5);
        EXPECT_GT(glm::dot(c.normal(), c.position), 0.9 * glm::length(c.position));
    }
}

// A unit-sphere quad mesh (a subdivided cube), as a soup of quads by index.
std::vector<std::array<uint32_t, 4>> sphereQuads(int n, std::vector<glm::dvec3>& points) {
    std::map<std::array<long, 3>, uint32_t> index;
    auto vertex = [&](glm::dvec3 p) {
        const std::array<long, 3> key = {std::lround(p.x * 1e6), std::lround(p.y * 1e6), std::lround(p.z * 1e6)};
        auto [it, fresh] = index.emplace(key, uint32_t(points.size()));
        if (fresh) points.push_back(glm::normalize(p));
        return it->second;
    };
    std::vector<std::array<uint32_t, 4>> quads;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign : {-1, 1})
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    auto at = [&](int a, int c) {
                        glm::dvec3 p(0.0);
                        p[axis] = sign;
                        p[(axis + 1) % 3] = -1.0 + 2.0 * a / n;
                        p[(axis + 2) % 3] = -1.0 + 2.0 * c / n;
                        return vertex(p);
                    };
                    std::array<uint32_t, 4> q = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
                    if (sign < 0) std::reverse(q.begin(), q.end());
                    quads.push_back(q);
                }
    return quads;
}

std::set<std::vector<uint32_t>> canonical(const std::vector<std::vector<uint32_t>>& faces) {
    std::set<std::vector<uint32_t>> out;
    for (auto f : faces) {
        std::rotate(f.begin(), std::min_element(f.begin(), f.end()), f.end());
        out.insert(f);
    }
    return out;
}

// The patch points as stencils of the cage are the patch points OpenSubdiv refines, for the
// rest cage and for a moved one (regular, Gregory end-cap and uniformly refined cages alike).
TEST(LimitSurface, PatchPointStencilsGiveThePatchPointsOfAnyCage) {
    for (const char* name : {"cube.gltf", "icosahedron.gltf", "torus.gltf", "ring_film.gltf"}) {
        SubdivisionSurface s = loadSubdivisionSurface(scene(name));
        const LimitSurface::PointStencils& stencils = s.limit.patchPointStencils();
        ASSERT_EQ(stencils.offsets.size(), s.limit.patchPoints().size() + 1) << name;
        auto near = [&](const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
            double worst = 0;
            for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::distance(a[i], b[i]));
            return worst;
        };
        EXPECT_LT(near(stencils.apply(s.limit.cagePositions()), s.limit.patchPoints()), 1e-12) << name;
        std::vector<glm::dvec3> moved = s.limit.cagePositions();
        std::mt19937 random(7);
        std::uniform_real_distribution<double> jitter(-0.1, 0.1);
        for (glm::dvec3& p : moved) p += glm::dvec3(jitter(random), jitter(random), jitter(random));
        s.limit.setCagePositions(moved);
        EXPECT_LT(near(stencils.apply(moved), s.limit.patchPoints()), 1e-12) << name;
    }
}

TEST(QuadRecovery, RecoversQuadsWhateverTheExporterDid) {
    std::vector<glm::dvec3> points;
    const auto quads = sphereQuads(6, points);
    std::vector<std::vector<uint32_t>> expected;
    for (const auto& q : quads) expected.push_back({q[0], q[1], q[2], q[3]});

    enum Style { Pairs, OtherDiagonal, Alternate, Shuffled, ReversedPairs };
    for (Style style : {Pairs, OtherDiagonal, Alternate, Shuffled, ReversedPairs}) {
        PolygonSoup soup;
        soup.positions = points;
        std::vector<std::vector<uint32_t>> tris;
        for (size_t k = 0; k < quads.size(); ++k) {
            const auto [a, b, c, d] = quads[k];
            const bool other = style == OtherDiagonal || (style == Alternate && k % 2);
            std::vector<std::vector<uint32_t>> pair = other ? std::vector<std::vector<uint32_t>>{{b, c, d}, {b, d, a}}
                                                            : std::vector<std::vector<uint32_t>>{{a, b, c}, {a, c, d}};
            if (style == ReversedPairs) std::swap(pair[0], pair[1]);
            tris.insert(tris.end(), pair.begin(), pair.end());
        }
        if (style == Shuffled) std::shuffle(tris.begin(), tris.end(), std::mt19937(4));
        for (auto& t : tris) soup.faces.push_back({t, true});
        const BaseMesh mesh = buildBaseMesh(soup, "soup");
        EXPECT_EQ(mesh.quads, int(quads.size())) << "style " << style;
        EXPECT_EQ(mesh.triangles, 0) << "style " << style;
        EXPECT_EQ(canonical(mesh.faces), canonical(expected)) << "style " << style;
    }
}

TEST(QuadRecovery, ConsecutivePairsWinOverBetterLookingPairsAcrossQuads) {
    // A sheared, jittered, gently curved quad sheet written as Blender does: each quad as two
    // consecutive triangles, the diagonal chosen per quad. Across two quads a pair of halves can
    // form a squarer quad than either real one; the exporter's pairing must still win.
    constexpr int kSide = 16;
    std::mt19937 random(7);
    std::uniform_real_distribution<double> jitter(-0.18, 0.18);
    PolygonSoup soup;
    for (int j = 0; j <= kSide; ++j)
        for (int i = 0; i <= kSide; ++i)
            soup.positions.push_back({i + 0.8 * j + jitter(random), j + jitter(random), 0.1 * std::sin(0.4 * i) * std::cos(0.3 * j)});
    std::vector<std::vector<uint32_t>> expected;
    std::bernoulli_distribution other_diagonal(0.5);
    for (int j = 0; j < kSide; ++j)
        for (int i = 0; i < kSide; ++i) {
            const uint32_t a = uint32_t(j * (kSide + 1) + i), b = a + 1, c = b + kSide + 1, d = a + kSide + 1;
            expected.push_back({a, b, c, d});
            if (other_diagonal(random)) {
                soup.faces.push_back({{b, c, d}, true});
                soup.faces.push_back({{b, d, a}, true});
            } else {
                soup.faces.push_back({{a, b, c}, true});
                soup.faces.push_back({{a, c, d}, true});
            }
        }
    const BaseMesh mesh = buildBaseMesh(soup, "blender-like sheet");
    EXPECT_EQ(mesh.quads, kSide * kSide);
    EXPECT_EQ(mesh.triangles, 0);
    EXPECT_EQ(canonical(mesh.faces), canonical(expected));
}

TEST(QuadRecovery, LeavesTrianglesThatMakeNoGoodQuad) {
    // An icosahedron's neighbours fold by 42 degrees: no pair is near-planar.
    const double t = (1 + std::sqrt(5.0)) / 2;
    PolygonSoup soup;
    soup.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    const std::vector<std::vector<uint32_t>> tris = {
        {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
        {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (const auto& tri : tris) soup.faces.push_back({tri, true});
    const BaseMesh mesh = buildBaseMesh(soup, "icosahedron");
    EXPECT_EQ(mesh.triangles, 20);
    EXPECT_EQ(mesh.quads, 0);
}

TEST(QuadRecovery, KeepsEachFilmsFacesTogetherAndPairsNoTwoFilms) {
    // A strip of two unit squares, each written as two triangles; each square's first triangle
    // belongs to film 1, its second to film 0 (interleaved, as a scene's nodes never are): no
    // quad mixes films, and the faces come film by film.
    PolygonSoup soup;
    soup.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
    soup.faces = {{{0, 1, 4}, true}, {{0, 4, 3}, true}, {{1, 2, 5}, true}, {{1, 5, 4}, true}};
    soup.films = {{0, "a"}, {1, "b"}};
    soup.face_film = {1, 0, 1, 0};
    const BaseMesh mesh = buildBaseMesh(soup, "two films");
    EXPECT_EQ(mesh.films, 2u);
    ASSERT_EQ(mesh.face_film.size(), mesh.faces.size());
    EXPECT_TRUE(std::is_sorted(mesh.face_film.begin(), mesh.face_film.end()));
    // One film's two triangles share a vertex, no edge: nothing pairs, every face stays a triangle.
    EXPECT_EQ(mesh.quads, 0);
    EXPECT_EQ(mesh.triangles, 4);
    // One film: the faces as before, in their order.
    soup.films.clear();
    soup.face_film.clear();
    const BaseMesh one = buildBaseMesh(soup, "one film");
    EXPECT_EQ(one.quads, 2);
    EXPECT_EQ(one.face_film, std::vector<uint32_t>(one.faces.size(), 0u));
}

TEST(Welding, JoinsSeamCopiesWithinARelativeTolerance) {
    PolygonSoup soup;
    // Two triangles of a unit square, with the diagonal's vertices duplicated (a UV seam) and
    // one copy off by 1e-9 of the size.
    soup.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1 + 1e-9, 0}, {0, 1, 0}};
    soup.faces = {{{0, 1, 2}, true}, {{3, 4, 5}, true}};
    const BaseMesh mesh = buildBaseMesh(soup, "seam");
    EXPECT_EQ(mesh.positions.size(), 4u);
    EXPECT_EQ(mesh.quads, 1);
    // Scaled up ten thousand times, the same relative offset still welds; a real gap does not.
    for (auto& p : soup.positions) p *= 1e4;
    EXPECT_EQ(buildBaseMesh(soup, "big").positions.size(), 4u);
    soup.positions[4].y += 1e4 * 1e-3;
    EXPECT_EQ(buildBaseMesh(soup, "gap").positions.size(), 5u);
}

TEST(Topology, NonManifoldEdgesAreAClearError) {
    PolygonSoup soup;
    // Three quads sharing the edge 0-1 (a "book" with three pages).
    soup.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 1}, {0, 0, 1}, {1, -1, 0}, {0, -1, 0}};
    soup.faces = {{{0, 1, 2, 3}, false}, {{1, 0, 5, 4}, false}, {{0, 1, 6, 7}, false}};
    try {
        buildSubdivisionSurface(soup, "book.gltf");
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("book.gltf: the surface is not a manifold"), std::string::npos) << what;
        EXPECT_NE(what.find("edge between vertices 0 and 1 (3 faces)"), std::string::npos) << what;
    }
    // Two faces running the same way along an edge: inconsistent orientation, also refused.
    soup.faces = {{{0, 1, 2, 3}, false}, {{0, 1, 6, 7}, false}};
    EXPECT_THROW(buildSubdivisionSurface(soup, "flipped.gltf"), InputError);
}

TEST(Topology, NgonsAreRefinedIntoQuads) {
    PolygonSoup soup;
    // A pentagonal prism: two pentagons and five quads (chi = 2).
    for (int z : {0, 1})
        for (int k = 0; k < 5; ++k)
            soup.positions.push_back({std::cos(2 * M_PI * k / 5), std::sin(2 * M_PI * k / 5), double(z)});
    soup.faces.push_back({{4, 3, 2, 1, 0}, false});
    soup.faces.push_back({{5, 6, 7, 8, 9}, false});
    for (uint32_t k = 0; k < 5; ++k) soup.faces.push_back({{k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k}, false});
    const SubdivisionSurface s = buildSubdivisionSurface(soup, "prism");
    EXPECT_EQ(s.base.ngons, 2);
    EXPECT_TRUE(s.cage.refined);
    EXPECT_EQ(s.limit.patchCount(), 2 * 5 + 5 * 4);
    EXPECT_EQ(s.topology.euler_characteristic, 2);
}

} // namespace
} // namespace bubble
