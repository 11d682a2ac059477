#include "scene/gltf_loader.h"

#include "scene/gltf_model.h"
#include "scene/input_error.h"
#include "scene/mesh_rig.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <set>

namespace bubble {

namespace {

using gltf::Validator;
using gltf::localTransform;

uint32_t readIndex(const Validator::View& v, size_t i) {
    const unsigned char* p = v.base + v.stride * i;
    switch (v.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t x; std::memcpy(&x, p, 2); return x; }
    default: { uint32_t x; std::memcpy(&x, p, 4); return x; }
    }
}

class SoupBuilder {
public:
    SoupBuilder(const Validator& check, const tinygltf::Model& model, PolygonSoup& soup)
        : check_(check), model_(model), soup_(soup) {}

    void addMesh(int node, int mesh_index, const glm::dmat4& transform, const std::string& node_where) {
        if (mesh_index < 0 || size_t(mesh_index) >= model_.meshes.size())
            check_.fail(node_where, "mesh " + std::to_string(mesh_index) + " does not exist (" +
                                        std::to_string(model_.meshes.size()) + " meshes)");
        ++soup_.meshes;
        const tinygltf::Mesh& mesh = model_.meshes[size_t(mesh_index)];
        if (mesh.primitives.empty()) check_.fail("meshes[" + std::to_string(mesh_index) + "]", "has no primitives");
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            placed_.push_back({node, mesh_index, p, uint32_t(soup_.positions.size())});
            addPrimitive(mesh.primitives[p], transform,
                         "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(p) + "]");
        }
        face_node_.resize(soup_.faces.size(), node);
    }
    const std::vector<int>& faceNode() const { return face_node_; }
    const std::vector<gltf::PlacedPrimitive>& placed() const { return placed_; }

private:
    void addPrimitive(const tinygltf::Primitive& prim, const glm::dmat4& transform, const std::string& where) {
        ++soup_.primitives;
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
            check_.fail(where, "mode " + std::to_string(mode) +
                                   " (points or lines) is not a surface; bubble needs triangles, strips or fans");
        const auto position = prim.attributes.find("POSITION");
        if (position == prim.attributes.end()) check_.fail(where, "has no POSITION attribute");
        const auto pv = check_.accessor(position->second, where + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3},
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT});
        const uint32_t base = uint32_t(soup_.positions.size());
        const bool mirrored = glm::determinant(glm::dmat3(transform)) < 0;
        for (size_t i = 0; i < pv.count; ++i) {
            float xyz[3];
            std::memcpy(xyz, pv.base + pv.stride * i, sizeof xyz);
            if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
                check_.fail(where + ".attributes.POSITION", "vertex " + std::to_string(i) + " is not finite (NaN or Inf)");
            soup_.positions.push_back(glm::dvec3(transform * glm::dvec4(xyz[0], xyz[1], xyz[2], 1.0)));
        }

        std::vector<uint32_t> indices;
        if (prim.indices >= 0) {
            const auto iv = check_.accessor(prim.indices, where + ".indices", {TINYGLTF_TYPE_SCALAR},
                                            {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
            indices.resize(iv.count);
            for (size_t i = 0; i < iv.count; ++i) {
                indices[i] = readIndex(iv, i);
                if (indices[i] >= pv.count)
                    check_.fail(where + ".indices", "index " + std::to_string(indices[i]) + " out of range for " +
                                                        std::to_string(pv.count) + " vertices");
            }
        } else {
            indices.resize(pv.count);
            for (size_t i = 0; i < pv.count; ++i) indices[i] = uint32_t(i);
        }

        std::vector<std::array<uint32_t, 3>> triangles;
        if (mode == TINYGLTF_MODE_TRIANGLES) {
            if (indices.size() % 3 != 0)
                check_.fail(where, std::to_string(indices.size()) + " indices do not make whole triangles");
            for (size_t i = 0; i + 2 < indices.size(); i += 3) triangles.push_back({indices[i], indices[i + 1], indices[i + 2]});
        } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            if (indices.size() < 3) check_.fail(where, "a triangle strip needs at least 3 indices");
            for (size_t i = 0; i + 2 < indices.size(); ++i) // every other triangle flips to keep the winding
                triangles.push_back(i % 2 == 0 ? std::array{indices[i], indices[i + 1], indices[i + 2]}
                                               : std::array{indices[i + 1], indices[i], indices[i + 2]});
        } else {
            if (indices.size() < 3) check_.fail(where, "a triangle fan needs at least 3 indices");
            for (size_t i = 1; i + 1 < indices.size(); ++i) triangles.push_back({indices[0], indices[i], indices[i + 1]});
        }

        std::set<std::array<uint32_t, 3>> seen;
        for (size_t t = 0; t < triangles.size(); ++t) {
            auto& tri = triangles[t];
            if (tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2])
                check_.fail(where, "triangle " + std::to_string(t) + " is degenerate (vertices " + std::to_string(tri[0]) +
                                       ", " + std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ")");
            auto key = tri;
            std::sort(key.begin(), key.end());
            if (!seen.insert(key).second)
                check_.fail(where, "triangle " + std::to_string(t) + " repeats an earlier triangle (vertices " +
                                       std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " + std::to_string(tri[2]) + ")");
            if (mirrored) std::swap(tri[1], tri[2]);
        }

        // FB_ngon_encoding: consecutive triangles whose first index agrees form one polygon (a fan).
        const bool ngon = prim.extensions.count("FB_ngon_encoding") != 0 && mode == TINYGLTF_MODE_TRIANGLES;
        for (size_t t = 0; t < triangles.size();) {
            SoupFace face;
            face.from_triangulation = !ngon;
            face.corners = {base + triangles[t][0], base + triangles[t][1], base + triangles[t][2]};
            size_t next = t + 1;
            if (ngon) {
                while (next < triangles.size() && triangles[next][0] == triangles[t][0] &&
                       triangles[next][1] == triangles[next - 1][2]) {
                    face.corners.push_back(base + triangles[next][2]);
                    ++next;
                }
            }
            soup_.faces.push_back(std::move(face));
            t = next;
        }
    }

    const Validator& check_;
    const tinygltf::Model& model_;
    PolygonSoup& soup_;
    std::vector<gltf::PlacedPrimitive> placed_;
    std::vector<int> face_node_;
};

} // namespace

bool gltf::isProp(const Validator& check, const tinygltf::Node& node, const std::string& where) {
    if (!node.extras.IsObject() || !node.extras.Has("bubble")) return false;
    const tinygltf::Value& b = node.extras.Get("bubble");
    if (!b.IsObject()) check.fail(where + ".extras.bubble", "must be an object");
    if (!b.Has(kPropKey)) return false;
    const tinygltf::Value& prop = b.Get(kPropKey);
    if (!prop.IsBool())
        check.fail(where + ".extras.bubble." + kPropKey,
                   "must be true or false, not a " + std::string(prop.IsNumber() ? "number" : "string or object"));
    return prop.Get<bool>();
}

PolygonSoup gltf::buildSoup(const std::string& file, const tinygltf::Model& model) {
    Validator check(file, model);
    // Extensions bubble reads correctly; a file that requires any other cannot be read as meant.
    const char* kUnderstood[] = {"KHR_lights_punctual", "KHR_materials_iridescence", "FB_ngon_encoding"};
    for (const std::string& required : model.extensionsRequired)
        if (std::find(std::begin(kUnderstood), std::end(kUnderstood), required) == std::end(kUnderstood))
            check.fail("extensionsRequired", "bubble does not support the required extension " + required);
    PolygonSoup soup;
    SoupBuilder builder(check, model, soup);

    // Walk the scene graph from the roots, with transforms; a cycle or a node reached twice is an error.
    const std::vector<int> roots = gltf::rootNodes(check, model);
    std::vector<int> visits(model.nodes.size(), 0);
    struct Item { int node; glm::dmat4 parent; };
    std::vector<Item> stack;
    for (int r : roots) stack.push_back({r, glm::dmat4(1.0)});
    while (!stack.empty()) {
        const Item item = stack.back();
        stack.pop_back();
        const std::string where = "nodes[" + std::to_string(item.node) + "]";
        if (item.node < 0 || size_t(item.node) >= model.nodes.size())
            check.fail(where, "does not exist (" + std::to_string(model.nodes.size()) + " nodes)");
        if (visits[size_t(item.node)]++)
            check.fail(where, "is reached twice in the node hierarchy (a cycle or a shared child)");
        const tinygltf::Node& node = model.nodes[size_t(item.node)];
        const glm::dmat4 world = item.parent * localTransform(check, node, where);
        if (node.mesh >= 0 && !gltf::isProp(check, node, where)) builder.addMesh(item.node, node.mesh, world, where);
        for (int c : node.children) stack.push_back({c, world});
    }
    // A file with meshes but no nodes: place each mesh once, untransformed.
    if (model.nodes.empty())
        for (size_t m = 0; m < model.meshes.size(); ++m) builder.addMesh(-1, int(m), glm::dmat4(1.0), "meshes");
    if (soup.faces.empty()) check.fail("scene", "contains no triangles (or only props)");
    // The films in node order, each face's film.
    std::vector<int> nodes(builder.faceNode().begin(), builder.faceNode().end());
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    for (int n : nodes) soup.films.push_back({n, n >= 0 ? model.nodes[size_t(n)].name : std::string()});
    for (int n : builder.faceNode())
        soup.face_film.push_back(uint32_t(std::lower_bound(nodes.begin(), nodes.end(), n) - nodes.begin()));
    soup.rig = buildMeshRig(check, model, builder.placed(), soup.positions.size());
    if (soup.rig) soup.positions = soup.rig->positionsAt(std::nullopt, 0.0); // morph weights and skins at rest
    return soup;
}

PolygonSoup loadGltfFromMemory(const std::string& name, const unsigned char* data, size_t size,
                               const std::string& base_dir, const GltfReadOptions& options) {
    return gltf::buildSoup(name, gltf::readModel(name, base_dir, data, size, options));
}

PolygonSoup loadGltf(const std::string& path, const GltfReadOptions& options) {
    return gltf::buildSoup(path, gltf::readModelFile(path, options));
}

} // namespace bubble
