#include "subdiv/subdivision_surface.h"

#include "scene/input_error.h"

#include <cmath>

namespace bubble {

namespace {

// Every patch must have a proper metric where the flow's cells lie: tangents neither zero nor
// parallel. A sliver face the loader let through would otherwise fail deep in the grid build.
void checkLimitSurface(const LimitSurface& limit, const BaseMesh& base, bool refined, const std::string& name) {
    std::vector<int> base_face_of_patch;
    for (size_t f = 0; f < base.faces.size(); ++f) // a uniform step makes an n-gon n consecutive quads
        base_face_of_patch.insert(base_face_of_patch.end(), refined ? base.faces[f].size() : 1, int(f));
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

} // namespace

SubdivisionSurface buildSubdivisionSurface(const PolygonSoup& soup, const std::string& name,
                                           const SurfaceOptions& options) {
    BaseMesh base = buildBaseMesh(soup, name);
    QuadCage cage = makeQuadCage(base, name);
    LimitSurface limit(cage.positions, cage.quads, name, options);
    checkLimitSurface(limit, base, cage.refined, name);
    PatchAtlas atlas = buildPatchAtlas(cage.quads);
    std::vector<std::vector<uint32_t>> faces;
    for (const auto& q : cage.quads) faces.push_back({q[0], q[1], q[2], q[3]});
    MeshTopology topology = analyseTopology(cage.positions.size(), faces);
    return {std::move(base), std::move(cage), std::move(limit), std::move(atlas), topology};
}

SubdivisionSurface loadSubdivisionSurface(const std::string& path, const SurfaceOptions& options) {
    return buildSubdivisionSurface(loadGltf(path), path, options);
}

} // namespace bubble
