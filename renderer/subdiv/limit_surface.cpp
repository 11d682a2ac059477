#include "subdiv/limit_surface.h"

#include "scene/input_error.h"

#include <opensubdiv/far/patchMap.h>
#include <opensubdiv/far/patchTableFactory.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyDescriptor.h>

#include <cmath>
#include <mutex>
#include <stdexcept>

namespace bubble {

bool LimitPoint::tryNormal(glm::dvec3& out) const {
    const double lu = glm::length(du), lv = glm::length(dv);
    if (!(lu > 0 && lv > 0 && std::isfinite(lu) && std::isfinite(lv))) return false;
    const glm::dvec3 n = glm::cross(du / lu, dv / lv);
    const double ln = glm::length(n);
    if (!(ln > 1e-9)) return false;
    out = n / ln;
    return true;
}

namespace Far = OpenSubdiv::Far;
namespace Sdc = OpenSubdiv::Sdc;

namespace {

// What PrimvarRefiner and the local-point stencils interpolate.
struct Point {
    glm::dvec3 p{0.0};
    void Clear(void* = nullptr) { p = glm::dvec3(0.0); }
    void AddWithWeight(const Point& src, double weight) { p += weight * src.p; }
};

std::unique_ptr<Far::TopologyRefiner> makeRefiner(size_t vertex_count, const std::vector<int>& sizes,
                                                  const std::vector<int>& indices) {
    Far::TopologyDescriptor desc;
    desc.numVertices = int(vertex_count);
    desc.numFaces = int(sizes.size());
    desc.numVertsPerFace = sizes.data();
    desc.vertIndicesPerFace = indices.data();
    Sdc::Options sdc;
    // Open films: the boundary curve is smooth and interpolates nothing but itself.
    sdc.SetVtxBoundaryInterpolation(Sdc::Options::VTX_BOUNDARY_EDGE_ONLY);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
    if (!refiner) throw std::runtime_error("OpenSubdiv could not build the topology");
    return refiner;
}

void requireManifold(size_t vertex_count, const std::vector<std::vector<uint32_t>>& faces, const std::string& name) {
    const MeshTopology t = analyseTopology(vertex_count, faces);
    if (t.non_manifold_edges)
        throw InputError(name + ": the surface is not a manifold: " + std::to_string(t.non_manifold_edges) +
                         " non-manifold edge(s), first the " + t.first_non_manifold +
                         "; each edge must join at most two faces, running opposite ways");
}

} // namespace

struct LimitSurface::Osd {
    std::unique_ptr<Far::TopologyRefiner> refiner;
    std::once_flag stencils_made;
    PointStencils stencils;
    std::unique_ptr<Far::PatchTable> patches;
    std::unique_ptr<Far::PatchMap> map;
};

LimitSurface::LimitSurface(const std::vector<glm::dvec3>& cage_positions,
                           const std::vector<std::array<uint32_t, 4>>& quads, const std::string& name,
                           const SurfaceOptions& options)
    : osd_(std::make_unique<Osd>()), cage_(cage_positions), quads_(quads) {
    for (size_t f = 0; f < quads.size(); ++f)
        for (uint32_t v : quads[f])
            if (v >= cage_positions.size()) throw std::invalid_argument("LimitSurface: quad index out of range");
    std::vector<std::vector<uint32_t>> as_faces;
    for (const auto& q : quads) as_faces.push_back({q[0], q[1], q[2], q[3]});
    requireManifold(cage_positions.size(), as_faces, name);

    std::vector<int> sizes(quads.size(), 4), indices;
    for (const auto& q : quads) indices.insert(indices.end(), q.begin(), q.end());
    osd_->refiner = makeRefiner(cage_positions.size(), sizes, indices);

    Far::PatchTableFactory::Options patch_options(options.isolation_level);
    patch_options.SetEndCapType(Far::PatchTableFactory::Options::ENDCAP_GREGORY_BASIS);
    patch_options.SetPatchPrecision<double>();
    patch_options.useInfSharpPatch = true;
    osd_->refiner->RefineAdaptive(patch_options.GetRefineAdaptiveOptions());
    osd_->patches.reset(Far::PatchTableFactory::Create(*osd_->refiner, patch_options));
    osd_->map = std::make_unique<Far::PatchMap>(*osd_->patches);

    const auto cvs = osd_->patches->GetPatchControlVerticesTable();
    cv_indices_.assign(cvs.begin(), cvs.end());
    setCagePositions(cage_positions);
}

const LimitSurface::PointStencils& LimitSurface::patchPointStencils() const {
    std::call_once(osd_->stencils_made, [this] {
        using Factory = Far::StencilTableFactoryReal<double>;
        Factory::Options options;
        options.generateControlVerts = true;       // the points start with the cage's own
        options.generateIntermediateLevels = true; // every refined level, in the points' order
        options.factorizeIntermediateLevels = true; // each in terms of the cage alone
        options.maxLevel = osd_->refiner->GetMaxLevel();
        std::unique_ptr<const Far::StencilTableReal<double>> vertices(Factory::Create(*osd_->refiner, options));
        std::unique_ptr<const Far::StencilTableReal<double>> all;
        if (const auto* local = osd_->patches->GetLocalPointStencilTable<double>(); local && local->GetNumStencils() > 0)
            all.reset(Factory::AppendLocalPointStencilTable(*osd_->refiner, vertices.get(), local, true));
        const Far::StencilTableReal<double>& table = all ? *all : *vertices;
        PointStencils& out = osd_->stencils;
        out.offsets.assign(1, 0);
        for (int size : table.GetSizes()) out.offsets.push_back(out.offsets.back() + uint32_t(size));
        out.sources.assign(table.GetControlIndices().begin(), table.GetControlIndices().end());
        out.weights = table.GetWeights();
    });
    return osd_->stencils;
}

std::vector<glm::dvec3> LimitSurface::PointStencils::apply(const std::vector<glm::dvec3>& cage) const {
    std::vector<glm::dvec3> out(offsets.size() - 1, glm::dvec3(0.0));
    for (size_t i = 0; i + 1 < offsets.size(); ++i)
        for (uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) out[i] += weights[k] * cage[sources[k]];
    return out;
}

LimitSurface::~LimitSurface() = default;
LimitSurface::LimitSurface(LimitSurface&&) noexcept = default;

void LimitSurface::setCagePositions(const std::vector<glm::dvec3>& positions) {
    if (positions.size() != size_t(osd_->refiner->GetLevel(0).GetNumVertices()))
        throw std::invalid_argument("setCagePositions: wrong number of control points");
    cage_ = positions;
    const int refined = osd_->refiner->GetNumVerticesTotal();
    const int local = osd_->patches->GetNumLocalPoints();
    std::vector<Point> points(size_t(refined + local));
    for (size_t i = 0; i < positions.size(); ++i) points[i].p = positions[i];
    Far::PrimvarRefinerReal<double> primvar(*osd_->refiner);
    Point* src = points.data();
    for (int level = 1; level <= osd_->refiner->GetMaxLevel(); ++level) {
        Point* dst = src + osd_->refiner->GetLevel(level - 1).GetNumVertices();
        primvar.Interpolate(level, src, dst);
        src = dst;
    }
    // ComputeLocalPointValues() assumes float stencils; ours are double (SetPatchPrecision).
    if (local) osd_->patches->GetLocalPointStencilTable<double>()->UpdateValues(points.data(), points.data() + refined);
    points_.resize(points.size());
    for (size_t i = 0; i < points.size(); ++i) points_[i] = points[i].p;
}

LimitPoint LimitSurface::evaluate(int patch, double u, double v) const {
    const Far::PatchTable::PatchHandle* handle = osd_->map->FindPatch(patch, u, v);
    if (!handle) throw std::out_of_range("LimitSurface::evaluate: no patch at the sample");
    double w[20], wu[20], wv[20];
    osd_->patches->EvaluateBasis(*handle, u, v, w, wu, wv);
    const auto cvs = osd_->patches->GetPatchVertices(*handle);
    LimitPoint out{glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
    for (int i = 0; i < cvs.size(); ++i) {
        const glm::dvec3& p = points_[size_t(cvs[i])];
        out.position += w[i] * p;
        out.du += wu[i] * p;
        out.dv += wv[i] * p;
    }
    return out;
}

PatchLocation LimitSurface::locate(int patch, double u, double v) const {
    const Far::PatchTable::PatchHandle* handle = osd_->map->FindPatch(patch, u, v);
    if (!handle) throw std::out_of_range("LimitSurface::locate: no patch at the sample");
    const Far::PatchParam param = osd_->patches->GetPatchParam(*handle);
    const Far::PatchDescriptor desc = osd_->patches->GetPatchArrayDescriptor(handle->arrayIndex);
    // The handle's vertIndex is relative to its patch array: take the offset in the whole table.
    const int offset = int(&osd_->patches->GetPatchVertices(*handle)[0] - &osd_->patches->GetPatchControlVerticesTable()[0]);
    return {int(desc.GetType()), param.field0, param.field1, offset, desc.GetNumControlVertices()};
}

QuadCage makeQuadCage(const BaseMesh& mesh, const std::string& name) {
    requireManifold(mesh.positions.size(), mesh.faces, name);
    QuadCage cage;
    if (mesh.allQuads()) {
        cage.positions = mesh.positions;
        for (const auto& f : mesh.faces) cage.quads.push_back({f[0], f[1], f[2], f[3]});
        return cage;
    }
    std::vector<int> sizes, indices;
    for (const auto& f : mesh.faces) {
        sizes.push_back(int(f.size()));
        indices.insert(indices.end(), f.begin(), f.end());
    }
    auto refiner = makeRefiner(mesh.positions.size(), sizes, indices);
    refiner->RefineUniform(Far::TopologyRefiner::UniformOptions(1));
    const auto& level = refiner->GetLevel(1);
    std::vector<Point> src(mesh.positions.size()), dst(size_t(level.GetNumVertices()));
    for (size_t i = 0; i < src.size(); ++i) src[i].p = mesh.positions[i];
    Point* out = dst.data();
    Far::PrimvarRefinerReal<double>(*refiner).Interpolate(1, src.data(), out);
    for (const auto& p : dst) cage.positions.push_back(p.p);
    Far::StencilTableFactoryReal<double>::Options stencil_options;
    stencil_options.generateIntermediateLevels = false;
    stencil_options.generateControlVerts = false;
    stencil_options.maxLevel = 1;
    const std::unique_ptr<const Far::StencilTableReal<double>> stencils(
        Far::StencilTableFactoryReal<double>::Create(*refiner, stencil_options));
    const std::vector<int>& sizes_of = stencils->GetSizes();
    const std::vector<Far::Index>& sources = stencils->GetControlIndices();
    cage.offsets.push_back(0);
    for (size_t c = 0; c < sizes_of.size(); ++c) cage.offsets.push_back(cage.offsets.back() + uint32_t(sizes_of[c]));
    cage.sources.assign(sources.begin(), sources.end());
    cage.weights = stencils->GetWeights();
    for (int f = 0; f < level.GetNumFaces(); ++f) {
        const auto v = level.GetFaceVertices(f);
        cage.quads.push_back({uint32_t(v[0]), uint32_t(v[1]), uint32_t(v[2]), uint32_t(v[3])});
    }
    cage.refined = true;
    return cage;
}

std::vector<glm::dvec3> QuadCage::positionsFrom(const std::vector<glm::dvec3>& base_positions) const {
    if (!refined) return base_positions;
    std::vector<glm::dvec3> out(offsets.size() - 1, glm::dvec3(0.0));
    for (size_t c = 0; c + 1 < offsets.size(); ++c)
        for (uint32_t k = offsets[c]; k < offsets[c + 1]; ++k) out[c] += weights[k] * base_positions[sources[k]];
    return out;
}

} // namespace bubble
