#pragma once
// The control mesh the surface is built on: the glTF soup welded (vertices split at UV or
// normal seams joined again), triangle pairs recovered as quads, n-gons kept whole.
#include "scene/gltf_loader.h"

#include <string>
#include <vector>

namespace bubble {

struct BaseMesh {
    std::vector<glm::dvec3> positions;
    std::vector<std::vector<uint32_t>> faces; // counter-clockwise
    // Base vertex i is soup vertex soup_vertex[i], the first of those welded into it: an
    // animated soup's positions give the base mesh's.
    std::vector<uint32_t> soup_vertex;
    // The soup's film of each face (PolygonSoup::films): faces come film by film, and a quad
    // pairs triangles of one film only.
    std::vector<uint32_t> face_film;
    uint32_t films = 1;
    std::vector<glm::dvec3> positionsFrom(const std::vector<glm::dvec3>& soup_positions) const;

    int quads = 0, triangles = 0, ngons = 0;
    bool allQuads() const { return triangles == 0 && ngons == 0; }
};

struct WeldOptions {
    double relative_tolerance = 1e-6; // of the bounding-box diagonal
};

// Welds, then pairs triangles into convex, near-planar quads, preferring the pairing that
// covers the most triangles. `name` is used in error messages.
BaseMesh buildBaseMesh(const PolygonSoup& soup, const std::string& name, const WeldOptions& options = {});

// Welding alone: out[i] is the merged index of soup vertex i; `merged` gets the positions.
std::vector<uint32_t> weldVertices(const std::vector<glm::dvec3>& positions, double tolerance,
                                   std::vector<glm::dvec3>& merged);

// Topology facts of a polygon mesh (any face sizes).
struct MeshTopology {
    int vertices = 0;          // referenced by some face
    int edges = 0;
    int faces = 0;
    int boundary_edges = 0;    // one face
    int non_manifold_edges = 0; // more than two faces, or two faces running the same way
    int extraordinary_vertices = 0; // interior valence != 4, boundary valence != 2 (faces)
    int components = 0;
    int euler_characteristic = 0; // V - E + F
    std::string first_non_manifold; // "edge between vertices a and b (3 faces)"
};

MeshTopology analyseTopology(size_t vertex_count, const std::vector<std::vector<uint32_t>>& faces);

} // namespace bubble
