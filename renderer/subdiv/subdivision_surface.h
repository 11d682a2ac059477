#pragma once
// From a glTF file to everything the flow and the renderer need: the base mesh (with what it
// was made of), the all-quad cage, its limit surface and the patch atlas.
#include "subdiv/limit_surface.h"
#include "subdiv/patch_atlas.h"

namespace bubble {

struct SubdivisionSurface {
    BaseMesh base;            // after welding and quad recovery, before the uniform step
    QuadCage cage;
    LimitSurface limit;
    PatchAtlas atlas;
    MeshTopology topology;    // of the cage
    std::shared_ptr<const MeshRig> rig; // what moves it (null: a still mesh)
    std::vector<SoupFilm> films;        // the scene's films (PolygonSoup::films; one unnamed where the soup names none)

    // Each film's first patch: a film's patches run from it to the next film's first.
    std::vector<uint32_t> filmFirstPatches() const;

    // The cage (same topology) over the soup's vertices moved to `soup_positions` (a
    // MeshRig's positionsAt), for LimitSurface::setCagePositions.
    std::vector<glm::dvec3> cageFromSoup(const std::vector<glm::dvec3>& soup_positions) const;
};

// The most patches around one vertex (an n-gon's face point included) the flow solves.
inline constexpr int kMaxValence = 32;

// Throws InputError naming the file on bad input, non-manifold topology, a vertex of more than
// kMaxValence faces, or a limit surface that folds over at its boundary.
SubdivisionSurface loadSubdivisionSurface(const std::string& path, const SurfaceOptions& options = {});
SubdivisionSurface buildSubdivisionSurface(const PolygonSoup& soup, const std::string& name,
                                           const SurfaceOptions& options = {});

} // namespace bubble
