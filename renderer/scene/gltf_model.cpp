#include "scene/gltf_model.h"

#include "base/input_file.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <filesystem>

namespace bubble::gltf {

namespace {

// Images are irrelevant to geometry: skip decoding them.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

} // namespace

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

namespace {

// tinygltf's file access, made safe: no shell expansion of names, and base/input_file.h's rule
// (regular files within the limit, inside the scene's folder unless allowed).
struct FileAccess {
    std::filesystem::path base_dir;
    GltfReadOptions options;
};

bool fileExists(const std::string& path, void*) {
    std::error_code ec;
    return std::filesystem::exists(path, ec);
}

std::string expandNothing(const std::string& path, void*) { return path; }

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    const auto& access = *static_cast<const FileAccess*>(user);
    auto refuse = [&](const std::string& why) {
        if (err) *err += "'" + path + "' " + why + "\n";
        return false;
    };
    std::string problem;
    const std::string file = fileInsideFolder(path, access.base_dir.string(), access.options.allow_outside_uris, problem);
    if (file.empty()) return refuse(problem);
    problem = readInputFile(file, "a file a glTF scene names", access.options.max_file_bytes, *out);
    return problem.empty() || refuse(problem);
}

bool writeNothing(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }

} // namespace

tinygltf::Model readModel(const std::string& name, const std::string& base_dir, const unsigned char* data, size_t size,
                          const GltfReadOptions& options) {
    checkJson(name, data, size);
    FileAccess access{base_dir, options};
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    loader.SetFsCallbacks({fileExists, expandNothing, readWholeFile, writeNothing, &access});
    loader.SetStoreOriginalJSONForExtrasAndExtensions(true); // tinygltf drops null values: the settings reader checks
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

tinygltf::Model readModelFile(const std::string& path, const GltfReadOptions& options) {
    std::vector<unsigned char> bytes;
    if (const std::string problem = readInputFile(path, "a glTF file", options.max_file_bytes, bytes); !problem.empty())
        throw InputError(path + ": " + problem);
    if (bytes.empty()) throw InputError(path + ": the file is empty");
    return readModel(path, sceneFolder(path), bytes.data(), bytes.size(), options);
}

std::string sceneFolder(const std::string& path) {
    const std::string folder = std::filesystem::path(path).parent_path().string();
    return folder.empty() ? "." : folder;
}

std::vector<int> rootNodes(const Validator& check, const tinygltf::Model& model) {
    if (!model.scenes.empty()) {
        const int scene = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (size_t(scene) >= model.scenes.size())
            check.fail("scene", "default scene " + std::to_string(scene) + " does not exist");
        return model.scenes[size_t(scene)].nodes;
    }
    std::vector<bool> is_child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
        for (int c : n.children)
            if (c >= 0 && size_t(c) < model.nodes.size()) is_child[size_t(c)] = true;
    std::vector<int> roots;
    for (size_t i = 0; i < model.nodes.size(); ++i)
        if (!is_child[i]) roots.push_back(int(i));
    return roots;
}

std::vector<std::pair<int, glm::dmat4>> worldTransforms(const Validator& check, const tinygltf::Model& model) {
    std::vector<std::pair<int, glm::dmat4>> out, stack;
    for (int r : rootNodes(check, model)) stack.push_back({r, glm::dmat4(1.0)});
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

} // namespace bubble::gltf
