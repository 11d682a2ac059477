#include "scene/gltf_loader.h"

#include "scene/input_error.h"
#include "scene/scene_settings.h"

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace bubble {

namespace {

// Images are irrelevant to geometry: skip decoding them.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

class Validator {
public:
    Validator(const std::string& file, const tinygltf::Model& model) : file_(file), model_(model) {}

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw InputError(file_ + ": " + where + ": " + what);
    }

    struct View {
        const unsigned char* base; // first element
        size_t stride;
        size_t count;
        int component_type;
        int components;
    };

    // Checks everything about accessor `index` used as `where`, returns a view onto its bytes.
    View accessor(int index, const std::string& where, std::initializer_list<int> allowed_types,
                  std::initializer_list<int> allowed_components) const {
        if (index < 0 || size_t(index) >= model_.accessors.size())
            fail(where, "accessor " + std::to_string(index) + " does not exist (" +
                            std::to_string(model_.accessors.size()) + " accessors)");
        const tinygltf::Accessor& a = model_.accessors[size_t(index)];
        const std::string name = "accessors[" + std::to_string(index) + "]";
        if (a.sparse.isSparse) fail(name, "sparse accessors are not supported for geometry");
        if (std::find(allowed_types.begin(), allowed_types.end(), a.type) == allowed_types.end())
            fail(name, "type " + typeName(a.type) + " cannot be used for " + where);
        if (std::find(allowed_components.begin(), allowed_components.end(), a.componentType) == allowed_components.end())
            fail(name, "component type " + std::to_string(a.componentType) + " cannot be used for " + where);
        if (a.count == 0) fail(name, "has no elements");
        if (a.bufferView < 0 || size_t(a.bufferView) >= model_.bufferViews.size())
            fail(name, "bufferView " + std::to_string(a.bufferView) + " does not exist (" +
                           std::to_string(model_.bufferViews.size()) + " bufferViews)");
        const tinygltf::BufferView& v = model_.bufferViews[size_t(a.bufferView)];
        const std::string view_name = "bufferViews[" + std::to_string(a.bufferView) + "]";
        if (v.buffer < 0 || size_t(v.buffer) >= model_.buffers.size())
            fail(view_name, "buffer " + std::to_string(v.buffer) + " does not exist");
        const size_t buffer_size = model_.buffers[size_t(v.buffer)].data.size();
        if (v.byteOffset > buffer_size || v.byteLength > buffer_size - v.byteOffset)
            fail(view_name, "bytes " + std::to_string(v.byteOffset) + "+" + std::to_string(v.byteLength) +
                                " run past the end of buffer " + std::to_string(v.buffer) + " (" +
                                std::to_string(buffer_size) + " bytes)");
        const size_t component_size = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
        const size_t components = size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
        const size_t element = component_size * components;
        size_t stride = v.byteStride ? v.byteStride : element;
        if (v.byteStride && (v.byteStride < element || v.byteStride % component_size != 0 || v.byteStride > 252))
            fail(view_name, "byteStride " + std::to_string(v.byteStride) + " does not fit " + std::to_string(element) +
                                "-byte elements");
        if (a.byteOffset % component_size != 0 || (v.byteOffset + a.byteOffset) % component_size != 0)
            fail(name, "byteOffset " + std::to_string(a.byteOffset) + " is not aligned to its " +
                           std::to_string(component_size) + "-byte components");
        // Last byte read: offset + stride * (count - 1) + element, computed without overflow.
        if (a.byteOffset > v.byteLength || a.count - 1 > (v.byteLength - a.byteOffset) / stride ||
            a.byteOffset + stride * (a.count - 1) + element > v.byteLength) {
            // In floating point: a hostile count overflows any integer type.
            char need[64];
            std::snprintf(need, sizeof need, "%.0f",
                          double(a.byteOffset) + double(stride) * double(a.count - 1) + double(element));
            fail(name, "reads past the end of " + view_name + " (needs " + need + " bytes, has " +
                           std::to_string(v.byteLength) + ")");
        }
        return {model_.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset, stride, a.count,
                a.componentType, int(components)};
    }

    static std::string typeName(int type) {
        switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return std::to_string(type);
        }
    }

    const std::string& file() const { return file_; }

private:
    std::string file_;
    const tinygltf::Model& model_;
};

uint32_t readIndex(const Validator::View& v, size_t i) {
    const unsigned char* p = v.base + v.stride * i;
    switch (v.component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t x; std::memcpy(&x, p, 2); return x; }
    default: { uint32_t x; std::memcpy(&x, p, 4); return x; }
    }
}

glm::dmat4 localTransform(const Validator& check, const tinygltf::Node& node, const std::string& where) {
    if (!node.matrix.empty()) {
        if (node.matrix.size() != 16) check.fail(where, "matrix must have 16 numbers");
        glm::dmat4 m = glm::make_mat4(node.matrix.data()); // column-major, as glTF
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r)
                if (!std::isfinite(m[c][r])) check.fail(where, "matrix has a non-finite entry");
        return m;
    }
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (!node.translation.empty()) {
        if (node.translation.size() != 3) check.fail(where, "translation must have 3 numbers");
        t = glm::translate(glm::dmat4(1.0), glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) check.fail(where, "rotation must have 4 numbers");
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]); // w, x, y, z
        if (!(std::abs(glm::length(q) - 1.0) < 1e-3)) check.fail(where, "rotation is not a unit quaternion");
        r = glm::mat4_cast(glm::normalize(q));
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3) check.fail(where, "scale must have 3 numbers");
        s = glm::scale(glm::dmat4(1.0), glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
    }
    const glm::dmat4 m = t * r * s;
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k)
            if (!std::isfinite(m[c][k])) check.fail(where, "transform has a non-finite entry");
    return m;
}

class SoupBuilder {
public:
    SoupBuilder(const Validator& check, const tinygltf::Model& model, PolygonSoup& soup)
        : check_(check), model_(model), soup_(soup) {}

    void addMesh(int mesh_index, const glm::dmat4& transform, const std::string& node_where) {
        if (mesh_index < 0 || size_t(mesh_index) >= model_.meshes.size())
            check_.fail(node_where, "mesh " + std::to_string(mesh_index) + " does not exist (" +
                                        std::to_string(model_.meshes.size()) + " meshes)");
        ++soup_.meshes;
        const tinygltf::Mesh& mesh = model_.meshes[size_t(mesh_index)];
        if (mesh.primitives.empty()) check_.fail("meshes[" + std::to_string(mesh_index) + "]", "has no primitives");
        for (size_t p = 0; p < mesh.primitives.size(); ++p)
            addPrimitive(mesh.primitives[p], transform,
                         "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(p) + "]");
    }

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
};

PolygonSoup buildSoup(const std::string& file, const tinygltf::Model& model) {
    Validator check(file, model);
    PolygonSoup soup;
    SoupBuilder builder(check, model, soup);

    // Walk the scene graph from the roots, with transforms; a cycle or a node reached twice is an error.
    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (size_t(scene) >= model.scenes.size()) check.fail("scene", "default scene " + std::to_string(scene) + " does not exist");
        roots = model.scenes[size_t(scene)].nodes;
    } else {
        std::vector<bool> is_child(model.nodes.size(), false);
        for (const auto& n : model.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < model.nodes.size()) is_child[size_t(c)] = true;
        for (size_t i = 0; i < model.nodes.size(); ++i)
            if (!is_child[i]) roots.push_back(int(i));
    }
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
        if (node.mesh >= 0) builder.addMesh(node.mesh, world, where);
        for (int c : node.children) stack.push_back({c, world});
    }
    // A file with meshes but no nodes: place each mesh once, untransformed.
    if (model.nodes.empty())
        for (size_t m = 0; m < model.meshes.size(); ++m) builder.addMesh(int(m), glm::dmat4(1.0), "meshes");
    if (soup.faces.empty()) check.fail("scene", "contains no triangles");
    return soup;
}

tinygltf::Model readModel(const std::string& name, const std::string& base_dir, const unsigned char* data, size_t size) {
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    tinygltf::Model model;
    std::string err, warn;
    const bool is_glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const bool ok = is_glb ? loader.LoadBinaryFromMemory(&model, &err, &warn, data, unsigned(size), base_dir)
                           : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(data),
                                                        unsigned(size), base_dir);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        throw InputError(name + ": not a readable glTF file: " + (err.empty() ? std::string("unknown error") : err));
    }
    return model;
}

PolygonSoup loadWith(const std::string& name, const std::string& base_dir, const unsigned char* data, size_t size) {
    return buildSoup(name, readModel(name, base_dir, data, size));
}

tinygltf::Model readModelFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path + ": cannot open the file");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (bytes.empty()) throw InputError(path + ": the file is empty");
    const std::string base_dir = std::filesystem::path(path).parent_path().string();
    return readModel(path, base_dir.empty() ? "." : base_dir, bytes.data(), bytes.size());
}

// World transforms of every node reached from the scene's roots.
std::vector<std::pair<int, glm::dmat4>> worldTransforms(const Validator& check, const tinygltf::Model& model) {
    std::vector<int> roots;
    if (!model.scenes.empty()) roots = model.scenes[size_t(std::max(model.defaultScene, 0))].nodes;
    std::vector<std::pair<int, glm::dmat4>> out, stack;
    for (int r : roots) stack.push_back({r, glm::dmat4(1.0)});
    while (!stack.empty() && out.size() <= model.nodes.size()) {
        auto [node, parent] = stack.back();
        stack.pop_back();
        if (node < 0 || size_t(node) >= model.nodes.size()) continue;
        const glm::dmat4 world = parent * localTransform(check, model.nodes[size_t(node)], "nodes[" + std::to_string(node) + "]");
        out.push_back({node, world});
        for (int c : model.nodes[size_t(node)].children) stack.push_back({c, world});
    }
    return out;
}

} // namespace

PolygonSoup loadGltfFromMemory(const std::string& name, const unsigned char* data, size_t size,
                               const std::string& base_dir) {
    return loadWith(name, base_dir, data, size);
}

PolygonSoup loadGltf(const std::string& path) { return buildSoup(path, readModelFile(path)); }

SceneSettings loadSceneSettings(const std::string& path) {
    const tinygltf::Model model = readModelFile(path);
    Validator check(path, model);
    SceneSettings s;
    for (const auto& [node, world] : worldTransforms(check, model)) {
        const tinygltf::Node& n = model.nodes[size_t(node)];
        if (!s.camera && n.camera >= 0 && size_t(n.camera) < model.cameras.size() &&
            model.cameras[size_t(n.camera)].type == "perspective") {
            const glm::dvec3 position(world * glm::dvec4(0, 0, 0, 1));
            const glm::dvec3 forward = glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0)));
            const double yfov = model.cameras[size_t(n.camera)].perspective.yfov;
            if (!(yfov > 0 && yfov < 3.1)) check.fail("cameras[" + std::to_string(n.camera) + "]", "yfov must be in (0, pi)");
            s.camera = SceneCamera{glm::vec3(position), glm::vec3(forward), float(yfov)};
        }
        const auto light = n.extensions.find("KHR_lights_punctual");
        if (!s.sun_direction && light != n.extensions.end() && light->second.Has("light")) {
            const int index = light->second.Get("light").GetNumberAsInt();
            if (index < 0 || size_t(index) >= model.lights.size())
                check.fail("nodes[" + std::to_string(node) + "]", "light " + std::to_string(index) + " does not exist");
            if (model.lights[size_t(index)].type == "directional") {
                s.sun_direction = glm::vec3(-glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0))));
                s.sun_intensity = float(model.lights[size_t(index)].intensity);
            }
        }
    }
    auto number = [&](const tinygltf::Value& v, const std::string& where, double lo, double hi) {
        if (!v.IsNumber()) check.fail(where, "must be a number");
        const double x = v.GetNumberAsDouble();
        if (!(x >= lo && x <= hi))
            check.fail(where, std::to_string(x) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return x;
    };
    for (size_t m = 0; m < model.materials.size(); ++m) {
        const auto ext = model.materials[m].extensions.find("KHR_materials_iridescence");
        if (ext == model.materials[m].extensions.end()) continue;
        const std::string where = "materials[" + std::to_string(m) + "].extensions.KHR_materials_iridescence.";
        const tinygltf::Value& v = ext->second;
        s.film_ior = v.Has("iridescenceIor") ? number(v.Get("iridescenceIor"), where + "iridescenceIor", 1.01, 4.0) : 1.3;
        s.fluid.thickness_min_nm = v.Has("iridescenceThicknessMinimum")
                                       ? number(v.Get("iridescenceThicknessMinimum"), where + "iridescenceThicknessMinimum", 0, 1e5)
                                       : 100.0;
        s.fluid.thickness_max_nm = v.Has("iridescenceThicknessMaximum")
                                       ? number(v.Get("iridescenceThicknessMaximum"), where + "iridescenceThicknessMaximum", 0, 1e5)
                                       : 400.0;
        if (s.fluid.thickness_max_nm < s.fluid.thickness_min_nm) check.fail(where + "iridescenceThicknessMaximum", "is below the minimum");
        break;
    }
    if (!model.scenes.empty()) {
        const tinygltf::Value& extras = model.scenes[size_t(std::max(model.defaultScene, 0))].extras;
        if (extras.IsObject() && extras.Has("bubble")) {
            const tinygltf::Value& b = extras.Get("bubble");
            if (!b.IsObject()) check.fail("scene.extras.bubble", "must be an object");
            for (const std::string& key : b.Keys()) {
                const std::string where = "scene.extras.bubble." + key;
                const tinygltf::Value& v = b.Get(key);
                FluidParams& f = s.fluid;
                if (key == "resolution") {
                    const double r = number(v, where, 16, 512);
                    if (std::fmod(r, 2.0) != 0) check.fail(where, "must be an even integer");
                    f.resolution = uint32_t(r);
                    s.has_resolution = true;
                } else if (key == "viscosity") f.viscosity = number(v, where, 0, 1);
                else if (key == "gravity") f.gravity = number(v, where, 0, 100);
                else if (key == "drainage") f.drainage = number(v, where, 0, 10);
                else if (key == "evaporation") f.evaporation = number(v, where, 0, 1e4);
                else if (key == "dt") f.dt = number(v, where, 1e-5, 1);
                else if (key == "seed") f.seed = uint64_t(number(v, where, 0, 9e15));
                else if (key == "exposure") s.exposure = float(number(v, where, 1e-3, 1e3));
                else if (key == "maccormack") {
                    if (!v.IsBool()) check.fail(where, "must be true or false");
                    f.maccormack = v.Get<bool>();
                } else if (key == "environment") {
                    if (!v.IsString() || v.Get<std::string>().empty()) check.fail(where, "must be an image file name");
                    const std::filesystem::path image(v.Get<std::string>());
                    s.environment = image.is_absolute() ? image.string()
                                                        : (std::filesystem::path(path).parent_path() / image).string();
                }
                else if (key == "thickness_min_nm") f.thickness_min_nm = number(v, where, 0, 1e5);
                else if (key == "thickness_max_nm") f.thickness_max_nm = number(v, where, 0, 1e5);
                else s.warnings.push_back(path + ": " + where + " is not a bubble setting (ignored)");
            }
        }
    }
    return s;
}

} // namespace bubble
