// The glTF's JSON checked before tinygltf reads it: tinygltf converts values recursively (a
// deeply nested file overflows the stack) and casts indices to int (2^32 reads index 0).
#include "scene/gltf_model.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace bubble::gltf {

namespace {

// Far deeper than any glTF (extras included) needs, far shallower than the stack allows.
constexpr int kMaxJsonDepth = 64;

// Every index field of glTF 2.0 and of the extensions bubble reads, as a path: `[]` runs over
// an array, `*` over an object's members.
constexpr const char* kIndexFields[] = {
    "scene",
    "scenes[].nodes[]",
    "nodes[].camera",
    "nodes[].skin",
    "nodes[].mesh",
    "nodes[].children[]",
    "nodes[].extensions.KHR_lights_punctual.light",
    "meshes[].primitives[].indices",
    "meshes[].primitives[].material",
    "meshes[].primitives[].attributes.*",
    "meshes[].primitives[].targets[].*",
    "accessors[].bufferView",
    "accessors[].sparse.indices.bufferView",
    "accessors[].sparse.values.bufferView",
    "bufferViews[].buffer",
    "textures[].sampler",
    "textures[].source",
    "images[].bufferView",
    "skins[].inverseBindMatrices",
    "skins[].skeleton",
    "skins[].joints[]",
    "animations[].channels[].sampler",
    "animations[].channels[].target.node",
    "animations[].samplers[].input",
    "animations[].samplers[].output",
    "materials[].pbrMetallicRoughness.baseColorTexture.index",
    "materials[].pbrMetallicRoughness.metallicRoughnessTexture.index",
    "materials[].normalTexture.index",
    "materials[].occlusionTexture.index",
    "materials[].emissiveTexture.index",
    "materials[].extensions.KHR_materials_iridescence.iridescenceTexture.index",
    "materials[].extensions.KHR_materials_iridescence.iridescenceThicknessTexture.index",
};

struct IndexCheck {
    const std::string& name;

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw InputError(name + ": " + where + ": " + what);
    }

    // An index: a whole number from 0 to INT32_MAX (tinygltf's int), written as such.
    void index(const nlohmann::json& v, const std::string& where) const {
        if (!v.is_number()) fail(where, "must be an index (a whole number), not " + v.dump());
        const double x = v.get<double>();
        if (v.is_number_float() && x != std::floor(x)) fail(where, v.dump() + " is not a whole number");
        if (x < 0) fail(where, "index " + v.dump() + " is negative");
        if (x > double(INT32_MAX)) fail(where, "index " + v.dump() + " is out of range (at most " + std::to_string(INT32_MAX) + ")");
    }

    // Follows `path` from `v` (named `where`), checking each index it reaches.
    void walk(const nlohmann::json& v, const char* path, const std::string& where) const {
        if (*path == '\0') return index(v, where);
        if (*path == '.') ++path;
        if (std::strncmp(path, "[]", 2) == 0) {
            if (!v.is_array()) return; // tinygltf names the wrong type
            for (size_t i = 0; i < v.size(); ++i) walk(v[i], path + 2, where + "[" + std::to_string(i) + "]");
            return;
        }
        if (!v.is_object()) return;
        const size_t length = std::strcspn(path, ".[");
        const std::string key(path, length);
        if (key == "*") {
            for (const auto& [member, value] : v.items()) walk(value, path + length, where + "." + member);
            return;
        }
        const auto found = v.find(key);
        if (found != v.end()) walk(*found, path + length, where.empty() ? key : where + "." + key);
    }
};

} // namespace

void checkJson(const std::string& name, const unsigned char* data, size_t size) {
    std::string_view text(reinterpret_cast<const char*>(data), size);
    if (size >= 20 && std::memcmp(data, "glTF", 4) == 0) { // a .glb: its JSON chunk, where it is whole
        uint32_t length = 0;
        std::memcpy(&length, data + 12, 4);
        if (length > size - 20) return; // tinygltf refuses it
        text = text.substr(20, length);
    }
    // nlohmann's parser keeps its own stack: the depth is refused before anything recurses.
    const auto depth_limit = [&](int depth, nlohmann::json::parse_event_t, nlohmann::json&) {
        if (depth > kMaxJsonDepth)
            throw InputError(name + ": the JSON nests arrays and objects deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        return true;
    };
    const nlohmann::json doc = nlohmann::json::parse(text, depth_limit, false);
    if (doc.is_discarded()) return; // not JSON: tinygltf says where
    const IndexCheck check{name};
    for (const char* path : kIndexFields) check.walk(doc, path, "");
}

} // namespace bubble::gltf
