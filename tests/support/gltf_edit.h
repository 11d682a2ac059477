#pragma once
// Editing a glTF document in memory for the loader's tests: the scenes' JSON, and data appended
// as a new buffer (a data URI), buffer view and accessor.
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace bubble::test {

inline nlohmann::json sceneJson(const std::string& name) {
    std::ifstream in(std::string(BUBBLE_SCENES_DIR) + "/" + name);
    return nlohmann::json::parse(in);
}

// `bytes` as an accessor of `count` elements of `type` ("SCALAR", "VEC3", "VEC4", "MAT4") with
// component type `component_type` (5126 float, 5121 unsigned byte, 5123 unsigned short); its index.
inline int addAccessor(nlohmann::json& doc, const std::vector<unsigned char>& bytes, int component_type, size_t count,
                       const char* type) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string base64;
    const size_t size = bytes.size();
    for (size_t i = 0; i < size; i += 3) {
        const uint32_t n = uint32_t(bytes[i]) << 16 | (i + 1 < size ? uint32_t(bytes[i + 1]) << 8 : 0) | (i + 2 < size ? bytes[i + 2] : 0);
        base64 += digits[n >> 18 & 63];
        base64 += digits[n >> 12 & 63];
        base64 += i + 1 < size ? digits[n >> 6 & 63] : '=';
        base64 += i + 2 < size ? digits[n & 63] : '=';
    }
    doc["buffers"].push_back({{"byteLength", size}, {"uri", "data:application/octet-stream;base64," + base64}});
    doc["bufferViews"].push_back({{"buffer", doc["buffers"].size() - 1}, {"byteLength", size}});
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1}, {"componentType", component_type},
                                {"count", count}, {"type", type}});
    return int(doc["accessors"].size() - 1);
}

inline size_t componentsOf(const std::string& type) {
    return type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
}

// Floats as an accessor of `type`; its index.
inline int addFloats(nlohmann::json& doc, const std::vector<float>& values, const char* type) {
    std::vector<unsigned char> bytes(values.size() * sizeof(float));
    std::memcpy(bytes.data(), values.data(), bytes.size());
    return addAccessor(doc, bytes, 5126, values.size() / componentsOf(type), type);
}

} // namespace bubble::test
