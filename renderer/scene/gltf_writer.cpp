#include "scene/gltf_writer.h"

#include "base/atomic_file.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace bubble {

std::string glbBytes(std::string json, std::string bin) {
    json.resize((json.size() + 3) & ~size_t(3), ' ');
    bin.resize((bin.size() + 3) & ~size_t(3), '\0');
    std::string out;
    auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67); // "glTF"
    u32(2);
    u32(uint32_t(12 + 8 + json.size() + 8 + bin.size()));
    u32(uint32_t(json.size()));
    u32(0x4E4F534A); // JSON
    out += json;
    u32(uint32_t(bin.size()));
    u32(0x004E4942); // BIN
    out += bin;
    return out;
}

void writeGlb(const std::string& path, const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices) {
    const size_t position_bytes = positions.size() * sizeof(glm::vec3);
    const size_t index_bytes = indices.size() * sizeof(uint32_t);
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const nlohmann::json doc = {
        {"asset", {{"version", "2.0"}, {"generator", "bubble"}}},
        {"buffers", {{{"byteLength", position_bytes + index_bytes}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", position_bytes}, {"target", 34962}},
          {{"buffer", 0}, {"byteOffset", position_bytes}, {"byteLength", index_bytes}, {"target", 34963}}}},
        {"accessors",
         {{{"bufferView", 0}, {"componentType", 5126}, {"count", positions.size()}, {"type", "VEC3"},
           {"min", {lo.x, lo.y, lo.z}}, {"max", {hi.x, hi.y, hi.z}}},
          {{"bufferView", 1}, {"componentType", 5125}, {"count", indices.size()}, {"type", "SCALAR"}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"mode", 4}}}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"scenes", {{{"nodes", {0}}}}},
        {"scene", 0},
    };
    std::string bin(position_bytes + index_bytes, '\0');
    std::memcpy(bin.data(), positions.data(), position_bytes);
    std::memcpy(bin.data() + position_bytes, indices.data(), index_bytes);
    const std::string out = glbBytes(doc.dump(), std::move(bin));
    writeFileAtomically(path, out);
}

void makeTorusMesh(int around, int tube, std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices) {
    positions.clear();
    indices.clear();
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) {
            const double u = 2 * M_PI * i / around, v = 2 * M_PI * j / tube;
            positions.push_back(glm::vec3((1 + 0.4 * std::cos(v)) * std::cos(u), 0.4 * std::sin(v),
                                          (1 + 0.4 * std::cos(v)) * std::sin(u)));
        }
    auto at = [&](int i, int j) { return uint32_t((i % around) * tube + (j % tube)); };
    for (int i = 0; i < around; ++i)
        for (int j = 0; j < tube; ++j) {
            const uint32_t a = at(i, j), b = at(i, j + 1), c = at(i + 1, j + 1), d = at(i + 1, j);
            indices.insert(indices.end(), {a, b, c, a, c, d});
        }
}

PolygonSoup makeTorusSoup(int around, int tube) {
    std::vector<glm::vec3> positions;
    std::vector<uint32_t> indices;
    makeTorusMesh(around, tube, positions, indices);
    PolygonSoup soup;
    for (const glm::vec3& p : positions) soup.positions.push_back(glm::dvec3(p));
    for (size_t t = 0; t + 2 < indices.size(); t += 3) soup.faces.push_back({{indices[t], indices[t + 1], indices[t + 2]}, true});
    soup.meshes = soup.primitives = 1;
    return soup;
}

} // namespace bubble
