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
};

// Throws InputError naming the file on bad input or non-manifold topology.
SubdivisionSurface loadSubdivisionSurface(const std::string& path, const SurfaceOptions& options = {});
SubdivisionSurface buildSubdivisionSurface(const PolygonSoup& soup, const std::string& name,
                                           const SurfaceOptions& options = {});

} // namespace bubble
