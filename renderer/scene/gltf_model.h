#pragma once
// The glTF model as tinygltf reads it, with the checks every reader of it needs: shared by the
// geometry loader and the scene-settings reader (internal to renderer/scene/).
#include "scene/gltf_loader.h"
#include "scene/input_error.h"

#include <tiny_gltf.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <memory>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace bubble::gltf {

// Fails with the file, the object and what is wrong; checks accessors and byte ranges.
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


// A node's local matrix (matrix, or translation * rotation * scale), every entry finite.
glm::dmat4 localTransform(const Validator& check, const tinygltf::Node& node, const std::string& where);

// Before tinygltf reads `data`: its JSON nests no deeper than a limit and every index field is a
// whole number tinygltf's int holds (it would wrap), naming the JSON path.
void checkJson(const std::string& name, const unsigned char* data, size_t size);

// External files resolve against `base_dir` and, unless allowed, must stay inside it.
tinygltf::Model readModel(const std::string& name, const std::string& base_dir, const unsigned char* data, size_t size,
                          const GltfReadOptions& options);
tinygltf::Model readModelFile(const std::string& path, const GltfReadOptions& options);
// The folder the files a scene names resolve against and must stay inside.
std::string sceneFolder(const std::string& path);

// The geometry of a model already read: every index and byte range checked.
PolygonSoup buildSoup(const std::string& file, const tinygltf::Model& model);

// A mesh primitive as buildSoup placed it: its node (-1: a file without nodes), mesh, primitive
// and where its vertices start in the soup.
struct PlacedPrimitive {
    int node;
    int mesh;
    size_t primitive;
    uint32_t first_vertex;
};
// What moves the placed primitives (morph targets, skins, animations); null when nothing does.
std::shared_ptr<const MeshRig> buildMeshRig(const Validator& check, const tinygltf::Model& model,
                                            const std::vector<PlacedPrimitive>& placed, size_t vertex_count);

// The scene's root nodes (the default scene's, else every node that is no one's child).
std::vector<int> rootNodes(const Validator& check, const tinygltf::Model& model);

// Whether the node's extras.bubble says "prop": true (a mesh that is no film: neither simulated
// nor drawn).
inline constexpr const char* kPropKey = "prop";
bool isProp(const Validator& check, const tinygltf::Node& node, const std::string& where);

// World transforms of every node reached from the scene's roots.
std::vector<std::pair<int, glm::dmat4>> worldTransforms(const Validator& check, const tinygltf::Model& model);

} // namespace bubble::gltf
