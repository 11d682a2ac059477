#pragma once
// The Catmull-Clark limit surface of an all-quad control cage through OpenSubdiv: a
// TopologyRefiner, an adaptive patch table with Gregory end caps, and evaluation of position
// and first derivatives at (patch, u, v), u and v in the patch's own ptex frame. This CPU
// evaluation in double precision is the reference the GPU evaluator is tested against.
#include "scene/base_mesh.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace bubble {

struct SurfaceOptions {
    int isolation_level = 3; // adaptive refinement depth around extraordinary vertices
};

struct LimitPoint {
    glm::dvec3 position;
    glm::dvec3 du; // dP/du
    glm::dvec3 dv; // dP/dv
    glm::dvec3 normal() const { return glm::normalize(glm::cross(du, dv)); }
    // The normal from unit tangents (no overflow for any finite coordinates); false where the
    // tangents are parallel or zero, as at some corners of high-valence vertices.
    bool tryNormal(glm::dvec3& out) const;
};

// Where a (patch, u, v) sample falls in the patch table, for the GPU evaluator.
struct PatchLocation {
    int patch_type;  // OpenSubdiv's Far::PatchDescriptor::Type (REGULAR, GREGORY_BASIS)
    uint32_t param0; // Far::PatchParam bit fields
    uint32_t param1;
    int cv_offset;   // into patchControlVertexIndices()
    int cv_count;
};

class LimitSurface {
public:
    // The cage: base mesh after the optional uniform step, every face a quad.
    // Throws InputError (with `name`) on non-manifold topology.
    LimitSurface(const std::vector<glm::dvec3>& cage_positions, const std::vector<std::array<uint32_t, 4>>& quads,
                 const std::string& name, const SurfaceOptions& options = {});
    ~LimitSurface();
    LimitSurface(LimitSurface&&) noexcept;

    int patchCount() const { return int(quads_.size()); }
    const std::vector<std::array<uint32_t, 4>>& quads() const { return quads_; }
    const std::vector<glm::dvec3>& cagePositions() const { return cage_; }

    // Moves the control points (same topology) and recomputes the patch points.
    void setCagePositions(const std::vector<glm::dvec3>& positions);

    LimitPoint evaluate(int patch, double u, double v) const;
    PatchLocation locate(int patch, double u, double v) const;

    // Every point the patches combine: refined vertices then end-cap local points.
    const std::vector<glm::dvec3>& patchPoints() const { return points_; }
    const std::vector<int>& patchControlVertexIndices() const { return cv_indices_; }

    // The patch points as weights of the cage's control points, one stencil per point: point i
    // is the sum over k in [offsets[i], offsets[i + 1]) of weights[k] x cage point sources[k].
    // The same patch table serves any cage of this topology, whose patch points these give
    // (the GPU evaluator moves a surface with them).
    struct PointStencils {
        std::vector<uint32_t> offsets, sources;
        std::vector<double> weights;
        std::vector<glm::dvec3> apply(const std::vector<glm::dvec3>& cage) const;
    };
    // Made on first call (once, whichever thread asks first).
    const PointStencils& patchPointStencils() const;

private:
    struct Osd;
    std::unique_ptr<Osd> osd_;
    std::vector<glm::dvec3> cage_;
    std::vector<std::array<uint32_t, 4>> quads_;
    std::vector<glm::dvec3> points_;
    std::vector<int> cv_indices_;
};

// The all-quad cage of a base mesh: itself if it is all quads, else one uniform Catmull-Clark
// step (every n-gon becomes n quads; the limit surface is unchanged).
struct QuadCage {
    std::vector<glm::dvec3> positions;
    std::vector<std::array<uint32_t, 4>> quads;
    bool refined = false;
    // The uniform step as weights of base vertices (refined only): cage vertex c is the sum over
    // k in [offsets[c], offsets[c + 1]) of weights[k] x base vertex sources[k].
    std::vector<uint32_t> offsets, sources;
    std::vector<double> weights;
    // The cage of the same topology over moved base-mesh vertices.
    std::vector<glm::dvec3> positionsFrom(const std::vector<glm::dvec3>& base_positions) const;
};
QuadCage makeQuadCage(const BaseMesh& mesh, const std::string& name);

} // namespace bubble
