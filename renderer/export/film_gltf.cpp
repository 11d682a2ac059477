#include "export/film_gltf.h"

#include "render/image_output.h"
#include "scene/gltf_model.h"
#include "scene/gltf_writer.h"

#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace bubble {

namespace {

constexpr int kFloat = 5126, kUnsignedInt = 5125, kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kLinear = 9729, kLinearMipmapLinear = 9987, kClampToEdge = 33071;

// The rotation that takes a glTF node's -Z (where cameras look and lights shine) to `direction`.
nlohmann::json rotationLookingAlong(glm::vec3 direction) {
    const glm::vec3 z = -glm::normalize(direction);
    const glm::vec3 up = std::abs(z.y) > 0.999f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    const glm::vec3 x = glm::normalize(glm::cross(up, z));
    const glm::vec3 y = glm::cross(z, x);
    const glm::quat q = glm::quat_cast(glm::mat3(x, y, z));
    return {q.x, q.y, q.z, q.w};
}

// Appends `bytes` to the binary chunk at a 4-byte boundary and returns its bufferView.
int addView(nlohmann::json& doc, std::string& bin, const void* bytes, size_t size, int target = 0) {
    bin.resize((bin.size() + 3) & ~size_t(3), '\0');
    nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (target) view["target"] = target;
    bin.append(static_cast<const char*>(bytes), size);
    doc["bufferViews"].push_back(view);
    return int(doc["bufferViews"].size()) - 1;
}

template <typename T> int addAccessor(nlohmann::json& doc, std::string& bin, const std::vector<T>& values, const char* type,
                                      int component_type, int target, bool bounds) {
    nlohmann::json accessor = {{"bufferView", addView(doc, bin, values.data(), values.size() * sizeof(T), target)},
                               {"componentType", component_type}, {"count", values.size()}, {"type", type}};
    if (bounds) {
        T lo = values.front(), hi = values.front();
        for (const T& v : values) lo = glm::min(lo, v), hi = glm::max(hi, v);
        accessor["min"] = nlohmann::json::array();
        accessor["max"] = nlohmann::json::array();
        for (int c = 0; c < T::length(); ++c) accessor["min"].push_back(lo[c]), accessor["max"].push_back(hi[c]);
    }
    doc["accessors"].push_back(accessor);
    return int(doc["accessors"].size()) - 1;
}

} // namespace

std::string filmGlb(const FilmMesh& mesh, double film_ior, const FilmTexture* texture, const FilmExportView& view) {
    nlohmann::json doc = {{"asset", {{"version", "2.0"}, {"generator", "bubble"}}},
                          {"bufferViews", nlohmann::json::array()},
                          {"accessors", nlohmann::json::array()}};
    std::string bin;
    const int positions = addAccessor(doc, bin, mesh.positions, "VEC3", kFloat, kArrayBuffer, true);
    const int normals = addAccessor(doc, bin, mesh.normals, "VEC3", kFloat, kArrayBuffer, false);
    const int uvs = addAccessor(doc, bin, mesh.uvs, "VEC2", kFloat, kArrayBuffer, false);
    const int indices = addView(doc, bin, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), kElementArrayBuffer);
    doc["accessors"].push_back({{"bufferView", indices}, {"componentType", kUnsignedInt}, {"count", mesh.indices.size()}, {"type", "SCALAR"}});
    const int index_accessor = int(doc["accessors"].size()) - 1;

    // A soap film: clear, smooth, see-through, thin-walled (volume thickness 0), its colour all
    // from interference in a film of the liquid's index between air on both sides.
    nlohmann::json material = {
        {"name", "soap film"},
        {"doubleSided", true},
        {"pbrMetallicRoughness", {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
        {"extensions",
         {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
          {"KHR_materials_volume", {{"thicknessFactor", 0.0}}},
          {"KHR_materials_ior", {{"ior", 1.0}}}}}};
    std::vector<std::string> used = {"KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior"};
    nlohmann::json iridescence = {{"iridescenceFactor", 1.0}, {"iridescenceIor", film_ior}};
    if (texture) {
        const int image_view = addView(doc, bin, texture->png.data(), texture->png.size());
        doc["images"] = {{{"bufferView", image_view}, {"mimeType", "image/png"}, {"name", "film thickness"}}};
        doc["samplers"] = {{{"magFilter", kLinear}, {"minFilter", kLinearMipmapLinear}, {"wrapS", kClampToEdge}, {"wrapT", kClampToEdge}}};
        doc["textures"] = {{{"source", 0}, {"sampler", 0}}};
        iridescence["iridescenceThicknessMinimum"] = texture->thickness_min_nm;
        iridescence["iridescenceThicknessMaximum"] = texture->thickness_max_nm;
        iridescence["iridescenceThicknessTexture"] = {{"index", 0}};
    }
    material["extensions"]["KHR_materials_iridescence"] = iridescence;
    used.push_back("KHR_materials_iridescence");
    doc["materials"] = nlohmann::json::array({material});
    const nlohmann::json primitive = {
        {"attributes", {{"POSITION", positions}, {"NORMAL", normals}, {"TEXCOORD_0", uvs}}},
        {"indices", index_accessor},
        {"material", 0},
        {"mode", 4}};
    doc["meshes"] = nlohmann::json::array({{{"name", "film"}, {"primitives", nlohmann::json::array({primitive})}}});

    nlohmann::json nodes = nlohmann::json::array({{{"name", "film"}, {"mesh", 0}}});
    doc["cameras"] = {{{"type", "perspective"},
                       {"perspective", {{"yfov", view.yfov}, {"aspectRatio", view.aspect}, {"znear", 0.01}, {"zfar", 1000.0}}}}};
    nodes.push_back({{"name", "camera"},
                     {"camera", 0},
                     {"translation", {view.camera_position.x, view.camera_position.y, view.camera_position.z}},
                     {"rotation", rotationLookingAlong(view.camera_forward)}});
    if (view.sun_direction) {
        doc["extensions"]["KHR_lights_punctual"] = {
            {"lights", {{{"name", "sun"}, {"type", "directional"}, {"color", {1.0, 1.0, 1.0}}, {"intensity", view.sun_intensity}}}}};
        nodes.push_back({{"name", "sun"}, {"rotation", rotationLookingAlong(-*view.sun_direction)}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
        used.push_back("KHR_lights_punctual");
    }
    doc["nodes"] = nodes;
    nlohmann::json roots = nlohmann::json::array();
    for (size_t k = 0; k < nodes.size(); ++k) roots.push_back(k);
    doc["scenes"] = {{{"nodes", roots}}};
    doc["scene"] = 0;
    doc["extensionsUsed"] = used;
    doc["buffers"] = {{{"byteLength", (bin.size() + 3) & ~size_t(3)}}};
    return glbBytes(doc.dump(), std::move(bin));
}

std::string filmFrameGlb(const FilmMesh& mesh, const FluidGrid& grid, const FluidState& state, double film_ior,
                         const FilmExportView& view, int texture_bits, ThicknessAtlas& atlas, FilmTexture& texture) {
    atlas = thicknessAtlas(grid, state);
    // Whole nanometres around the frame's range: all the texture's levels used.
    texture.thickness_min_nm = std::floor(double(atlas.min_nm));
    texture.thickness_max_nm = std::max(std::ceil(double(atlas.max_nm)), texture.thickness_min_nm + 1.0);
    texture.png = iridescencePng(atlas, texture.thickness_min_nm, texture.thickness_max_nm, texture_bits);
    return filmGlb(mesh, film_ior, &texture, view);
}

std::optional<IridescenceThickness> readIridescenceThickness(const std::string& path, bool allow_outside_uris) {
    GltfReadOptions options;
    options.allow_outside_uris = allow_outside_uris;
    const tinygltf::Model model = gltf::readModelFile(path, options);
    const gltf::Validator check(path, model);
    for (size_t m = 0; m < model.materials.size(); ++m) {
        const auto ext = model.materials[m].extensions.find("KHR_materials_iridescence");
        if (ext == model.materials[m].extensions.end() || !ext->second.Has("iridescenceThicknessTexture")) continue;
        const std::string where = "materials[" + std::to_string(m) + "].extensions.KHR_materials_iridescence";
        const tinygltf::Value& v = ext->second;
        IridescenceThickness result;
        result.minimum_nm = v.Has("iridescenceThicknessMinimum") ? v.Get("iridescenceThicknessMinimum").GetNumberAsDouble() : 100.0;
        result.maximum_nm = v.Has("iridescenceThicknessMaximum") ? v.Get("iridescenceThicknessMaximum").GetNumberAsDouble() : 400.0;
        const tinygltf::Value& info = v.Get("iridescenceThicknessTexture");
        const int texture = info.Has("index") ? info.Get("index").GetNumberAsInt() : -1;
        if (texture < 0 || size_t(texture) >= model.textures.size()) check.fail(where, "thickness texture " + std::to_string(texture) + " does not exist");
        const int source = model.textures[size_t(texture)].source;
        if (source < 0 || size_t(source) >= model.images.size()) check.fail("textures[" + std::to_string(texture) + "]", "has no image");
        const tinygltf::Image& image = model.images[size_t(source)];
        const std::string image_name = "images[" + std::to_string(source) + "]";
        if (image.bufferView < 0 || size_t(image.bufferView) >= model.bufferViews.size())
            check.fail(image_name, "is not embedded in a bufferView (bubble reads back what it exports)");
        const tinygltf::BufferView& bv = model.bufferViews[size_t(image.bufferView)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size()) check.fail(image_name, "its bufferView has no buffer");
        const auto& data = model.buffers[size_t(bv.buffer)].data;
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset) check.fail(image_name, "its bytes lie outside the buffer");
        const std::vector<unsigned char> bytes(data.begin() + ptrdiff_t(bv.byteOffset), data.begin() + ptrdiff_t(bv.byteOffset + bv.byteLength));
        DecodedImage decoded;
        try {
            decoded = decodeImage(path + " " + image_name + ".png", bytes);
        } catch (const std::exception& e) {
            check.fail(image_name, e.what());
        }
        if (decoded.channels < 2) check.fail(image_name, "has no green channel");
        result.width = decoded.width;
        result.height = decoded.height;
        result.bits = decoded.bits;
        for (size_t t = 0; t < size_t(decoded.width) * decoded.height; ++t) {
            const float* texel = &decoded.pixels[t * size_t(decoded.channels)];
            if (decoded.channels == 4 && texel[3] <= 0.0f) continue;
            result.thickness_nm.push_back(float(result.minimum_nm + (result.maximum_nm - result.minimum_nm) * texel[1]));
        }
        return result;
    }
    return std::nullopt;
}

} // namespace bubble
