#include "subdiv/subdivision_surface.h"

#include "scene/input_error.h"

#include <cmath>
#include <cstdio>

namespace bubble {

namespace {

// Every patch must have a proper metric where the flow's cells lie: tangents neither zero nor
// parallel. A sliver face the loader let through would otherwise fail deep in the grid build.
std::vector<int> baseFaceOfPatch(const BaseMesh& base, bool refined) {
    std::vector<int> base_face_of_patch;
    for (size_t f = 0; f < base.faces.size(); ++f) // a uniform step makes an n-gon n consecutive quads
        base_face_of_patch.insert(base_face_of_patch.end(), refined ? base.faces[f].size() : 1, int(f));
    return base_face_of_patch;
}

void checkLimitSurface(const LimitSurface& limit, const std::vector<int>& base_face_of_patch, const std::string& name) {
    constexpr int kSamples = 4;
    for (int p = 0; p < limit.patchCount(); ++p)
        for (int j = 0; j < kSamples; ++j)
            for (int i = 0; i < kSamples; ++i) {
                const LimitPoint point = limit.evaluate(p, (i + 0.5) / kSamples, (j + 0.5) / kSamples);
                glm::dvec3 normal;
                if (!point.tryNormal(normal) || !std::isfinite(point.position.x + point.position.y + point.position.z)) {
                    const int face = size_t(p) < base_face_of_patch.size() ? base_face_of_patch[size_t(p)] : -1;
                    throw InputError(name + ": the limit surface of face " + std::to_string(face) + " (patch " +
                                     std::to_string(p) + ") is degenerate: its tangents are parallel or zero");
                }
            }
}

// The flow's pressure solve is stable and convergent up to kMaxValence patches around a vertex
// (tested on discs of 3 to 32 quads); at 64 it diverges. An n-gon's uniform step makes n
// quads around its face point, so its corners count the same way.
void checkValences(const BaseMesh& base, bool refined, const std::string& name) {
    std::vector<int> faces_around(base.positions.size(), 0);
    for (const auto& f : base.faces)
        for (uint32_t v : f) ++faces_around[v];
    const std::string limit = "; the flow is stable up to " + std::to_string(kMaxValence) + " (split it into smaller fans)";
    for (size_t v = 0; v < faces_around.size(); ++v)
        if (faces_around[v] > kMaxValence) {
            const glm::dvec3 at = base.positions[v];
            char where[96];
            std::snprintf(where, sizeof where, "the vertex at (%.6g, %.6g, %.6g)", at.x, at.y, at.z);
            throw InputError(name + ": " + where + " has " + std::to_string(faces_around[v]) + " faces around it (valence " +
                             std::to_string(faces_around[v]) + ")" + limit);
        }
    if (refined)
        for (size_t f = 0; f < base.faces.size(); ++f)
            if (base.faces[f].size() > size_t(kMaxValence))
                throw InputError(name + ": face " + std::to_string(f) + " is an n-gon of " + std::to_string(base.faces[f].size()) +
                                 " corners: its face point has as many quads around it (valence " +
                                 std::to_string(base.faces[f].size()) + ")" + limit);
}

// A sharply concave corner of an open surface pulls the limit's boundary curve past the
// surface inside it, and the patch folds over itself there (a star n-gon's inner corners):
// the normal on its boundary turns against the one an eighth of the patch further in. A
// smooth surface turns far less than a right angle in that distance.
void checkBoundaryFolds(const LimitSurface& limit, const PatchAtlas& atlas, const std::vector<int>& base_face_of_patch,
                        const std::string& name) {
    constexpr int kAlong = 32;
    constexpr double kDepth = 0.125;
    for (int p = 0; p < limit.patchCount(); ++p)
        for (int k = 0; k < 4; ++k) {
            if (!atlas.edges[size_t(p)][size_t(k)].boundary()) continue;
            for (int i = 0; i < kAlong; ++i) {
                const double t = (i + 0.5) / kAlong;
                // Edge k: 0 v = 0, 1 u = 1, 2 v = 1, 3 u = 0 (patch_atlas.h), and the point inside it.
                const glm::dvec2 on[4] = {{t, 0}, {1, t}, {t, 1}, {0, t}};
                const glm::dvec2 in[4] = {{t, kDepth}, {1 - kDepth, t}, {t, 1 - kDepth}, {kDepth, t}};
                glm::dvec3 edge_normal, inner_normal;
                const bool both = limit.evaluate(p, on[k].x, on[k].y).tryNormal(edge_normal) &&
                                  limit.evaluate(p, in[k].x, in[k].y).tryNormal(inner_normal);
                if (both && glm::dot(edge_normal, inner_normal) >= 0) continue;
                const int face = size_t(p) < base_face_of_patch.size() ? base_face_of_patch[size_t(p)] : -1;
                throw InputError(name + ": the limit surface of face " + std::to_string(face) + " (patch " + std::to_string(p) +
                                 ") folds over itself at its boundary: a corner there is too sharply concave (split the face)");
            }
        }
}

} // namespace

SubdivisionSurface buildSubdivisionSurface(const PolygonSoup& soup, const std::string& name,
                                           const SurfaceOptions& options) {
    BaseMesh base = buildBaseMesh(soup, name);
    checkValences(base, !base.allQuads(), name); // the uniform step's cage: an n-gon's face point among its vertices
    QuadCage cage = makeQuadCage(base, name);
    LimitSurface limit(cage.positions, cage.quads, name, options);
    const std::vector<int> base_face_of_patch = baseFaceOfPatch(base, cage.refined);
    checkLimitSurface(limit, base_face_of_patch, name);
    PatchAtlas atlas = buildPatchAtlas(cage.quads);
    checkBoundaryFolds(limit, atlas, base_face_of_patch, name);
    std::vector<std::vector<uint32_t>> faces;
    for (const auto& q : cage.quads) faces.push_back({q[0], q[1], q[2], q[3]});
    MeshTopology topology = analyseTopology(cage.positions.size(), faces);
    std::vector<SoupFilm> films = soup.films.empty() ? std::vector<SoupFilm>(1) : soup.films;
    return {std::move(base), std::move(cage), std::move(limit), std::move(atlas), topology, soup.rig, std::move(films)};
}

std::vector<uint32_t> SubdivisionSurface::filmFirstPatches() const {
    std::vector<uint32_t> first(films.size(), 0);
    const std::vector<int> base_face_of_patch = baseFaceOfPatch(base, cage.refined);
    for (size_t p = base_face_of_patch.size(); p-- > 0;) {
        const size_t face = size_t(base_face_of_patch[p]);
        const uint32_t film = face < base.face_film.size() ? base.face_film[face] : 0u;
        if (film < first.size()) first[film] = uint32_t(p);
    }
    return first;
}

std::vector<glm::dvec3> SubdivisionSurface::cageFromSoup(const std::vector<glm::dvec3>& soup_positions) const {
    return cage.positionsFrom(base.positionsFrom(soup_positions));
}

SubdivisionSurface loadSubdivisionSurface(const std::string& path, const SurfaceOptions& options) {
    return buildSubdivisionSurface(loadGltf(path), path, options);
}

} // namespace bubble
