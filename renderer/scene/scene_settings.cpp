#include "scene/scene_settings.h"

#include "scene/gltf_model.h"
#include "scene/setting_ranges.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <filesystem>

namespace bubble {

namespace {

// `path` names the file in messages and resolves the environment image.
SceneSettings readSettings(const std::string& path, const tinygltf::Model& model) {
    gltf::Validator check(path, model);
    SceneSettings s;
    for (const auto& [node, world] : gltf::worldTransforms(check, model)) {
        const tinygltf::Node& n = model.nodes[size_t(node)];
        if (!s.camera && n.camera >= 0 && size_t(n.camera) < model.cameras.size() &&
            model.cameras[size_t(n.camera)].type == "perspective") {
            const glm::dvec3 position(world * glm::dvec4(0, 0, 0, 1));
            const glm::dvec3 view_axis(world * glm::dvec4(0, 0, -1, 0));
            if (!(glm::length(view_axis) > 1e-12))
                check.fail("nodes[" + std::to_string(node) + "]", "the camera's transform has no view direction (a scale of 0?)");
            const glm::dvec3 forward = glm::normalize(view_axis);
            const double yfov = model.cameras[size_t(n.camera)].perspective.yfov;
            if (!(yfov > 0 && yfov < 3.1))
                check.fail("cameras[" + std::to_string(n.camera) + "]", "yfov must be in (0, 3.1) radians, got " + std::to_string(yfov));
            s.camera = SceneCamera{glm::vec3(position), glm::vec3(forward), float(yfov)};
        }
        const auto light = n.extensions.find("KHR_lights_punctual");
        if (!s.sun_direction && light != n.extensions.end() && light->second.Has("light")) {
            const int index = light->second.Get("light").GetNumberAsInt();
            if (index < 0 || size_t(index) >= model.lights.size())
                check.fail("nodes[" + std::to_string(node) + "]", "light " + std::to_string(index) + " does not exist");
            if (model.lights[size_t(index)].type == "directional") {
                const glm::dvec3 axis(world * glm::dvec4(0, 0, -1, 0));
                if (!(glm::length(axis) > 1e-12))
                    check.fail("nodes[" + std::to_string(node) + "]", "the light's transform has no direction (a scale of 0?)");
                const double intensity = model.lights[size_t(index)].intensity;
                if (!(intensity >= 0 && intensity <= 1e6))
                    check.fail("lights[" + std::to_string(index) + "]", "intensity " + std::to_string(intensity) +
                                                                         " is outside [0, 1e6]");
                s.sun_direction = glm::vec3(-glm::normalize(axis));
                s.sun_intensity = float(intensity);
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
    auto setting = [&](const tinygltf::Value& v, const std::string& where, const char* key) {
        if (!v.IsNumber()) check.fail(where, "must be a number");
        const std::string problem = settingProblem(settingRange(key), v.GetNumberAsDouble());
        if (!problem.empty()) check.fail(where, problem);
        return v.GetNumberAsDouble();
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
        const tinygltf::Scene& scene = model.scenes[size_t(std::max(model.defaultScene, 0))]; // index checked by buildSoup
        // tinygltf leaves out null values (and objects left empty by that): find them in the original JSON.
        const auto original = nlohmann::json::parse(scene.extras_json_string, nullptr, false);
        if (original.is_object() && original.contains("bubble")) {
            if (!original["bubble"].is_object()) check.fail("scene.extras.bubble", "must be an object");
            for (const auto& [key, value] : original["bubble"].items())
                if (value.is_null()) check.fail("scene.extras.bubble." + key, "is null; give a value or leave the key out");
        }
        const tinygltf::Value& extras = scene.extras;
        if (extras.IsObject() && extras.Has("bubble")) {
            const tinygltf::Value& b = extras.Get("bubble");
            if (!b.IsObject()) check.fail("scene.extras.bubble", "must be an object");
            for (const std::string& key : b.Keys()) {
                const std::string where = "scene.extras.bubble." + key;
                const tinygltf::Value& v = b.Get(key);
                FluidParams& f = s.fluid;
                if (key == "resolution") {
                    f.resolution = uint32_t(setting(v, where, "resolution"));
                    s.has_resolution = true;
                } else if (auto row = std::find_if(std::begin(kPhysicsSettings), std::end(kPhysicsSettings),
                                                   [&](const PhysicsSetting& r) { return key == r.key; });
                           row != std::end(kPhysicsSettings)) {
                    f.*(row->member) = setting(v, where, row->key);
                } else if (key == "model") {
                    const auto model = v.IsString() ? filmModelNamed(v.Get<std::string>()) : std::nullopt;
                    if (!model) check.fail(where, "must be \"chemomechanical\" or \"stam\"");
                    f.model = *model;
                } else if (key == "seed") f.seed = uint64_t(setting(v, where, "seed"));
                else if (key == "exposure") s.exposure = float(setting(v, where, "exposure"));
                else if (key == "maccormack" || key == "uniform_surfactant") {
                    if (!v.IsBool()) check.fail(where, "must be true or false");
                    (key == "maccormack" ? f.maccormack : f.uniform_surfactant) = v.Get<bool>();
                } else if (key == "environment") {
                    if (!v.IsString() || v.Get<std::string>().empty()) check.fail(where, "must be an image file name");
                    const std::filesystem::path image(v.Get<std::string>());
                    s.environment = image.is_absolute() ? image.string()
                                                        : (std::filesystem::path(path).parent_path() / image).string();
                }
                else if (key == "burst_at") {
                    if (!v.IsArray() || v.ArrayLen() != 3) check.fail(where, "must be [x, y, z], a point in the scene");
                    glm::dvec3 at;
                    for (int k = 0; k < 3; ++k) at[k] = setting(v.Get(k), where + "[" + std::to_string(k) + "]", "burst_at");
                    s.burst.at = at;
                } else if (key == "burst_time") s.burst.time = setting(v, where, "burst_time");
                else if (key == "burst_slowdown") s.burst.slowdown = setting(v, where, "burst_slowdown");
                else if (key == "droplets") {
                    if (!v.IsBool()) check.fail(where, "must be true or false");
                    s.burst.droplets = v.Get<bool>();
                }
                else if (key == "thickness_min_nm") f.thickness_min_nm = setting(v, where, "thickness_min_nm");
                else if (key == "thickness_max_nm") f.thickness_max_nm = setting(v, where, "thickness_max_nm");
                else s.warnings.push_back(path + ": " + where + " is not a bubble setting (ignored)");
            }
            if (s.fluid.thickness_min_nm > s.fluid.thickness_max_nm)
                check.fail("scene.extras.bubble", "thickness_min_nm " + std::to_string(s.fluid.thickness_min_nm) +
                                                      " is above thickness_max_nm " + std::to_string(s.fluid.thickness_max_nm));
        }
    }
    return s;
}

} // namespace

std::optional<FilmModel> filmModelNamed(const std::string& name) {
    for (FilmModel m : {FilmModel::Chemomechanical, FilmModel::Stam})
        if (name == filmModelName(m)) return m;
    return std::nullopt;
}

SceneFile loadSceneFile(const std::string& path, const GltfReadOptions& options) {
    const tinygltf::Model model = gltf::readModelFile(path, options);
    PolygonSoup soup = gltf::buildSoup(path, model); // validates the scene graph first
    return {std::move(soup), readSettings(path, model)};
}

SceneFile sceneFileFromMemory(const std::string& name, const unsigned char* data, size_t size,
                              const std::string& base_dir, const GltfReadOptions& options) {
    const tinygltf::Model model = gltf::readModel(name, base_dir, data, size, options);
    PolygonSoup soup = gltf::buildSoup(name, model);
    return {std::move(soup), readSettings(name, model)};
}

} // namespace bubble
