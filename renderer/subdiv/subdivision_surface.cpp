#include "subdiv/subdivision_surface.h"

namespace bubble {

SubdivisionSurface buildSubdivisionSurface(const PolygonSoup& soup, const std::string& name,
                                           const SurfaceOptions& options) {
    BaseMesh base = buildBaseMesh(soup, name);
    QuadCage cage = makeQuadCage(base, name);
    LimitSurface limit(cage.positions, cage.quads, name, options);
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
