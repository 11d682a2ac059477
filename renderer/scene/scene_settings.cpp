#include "scene/scene_settings.h"

#include "scene/gltf_model.h"
#include "scene/setting_ranges.h"
#include "scene/gltf_writer.h"
#include "base/atomic_file.h"
#include "base/input_file.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <filesystem>

namespace bubble {

namespace {

// The translation and rotation channels of every animation that targets node `node`.
void readCameraAnimation(const gltf::Validator& check, const tinygltf::Model& model, int node, SceneCamera& camera) {
    for (size_t a = 0; a < model.animations.size(); ++a) {
        const tinygltf::Animation& animation = model.animations[a];
        for (size_t c = 0; c < animation.channels.size(); ++c) {
            const tinygltf::AnimationChannel& ch = animation.channels[c];
            if (ch.target_node != node || (ch.target_path != "translation" && ch.target_path != "rotation")) continue;
            const std::string where = "animations[" + std::to_string(a) + "].channels[" + std::to_string(c) + "]";
            if (!model.nodes[size_t(node)].matrix.empty())
                check.fail(where, "animates a camera node given by a matrix (glTF: animated nodes use translation, rotation, scale)");
            CameraChannel out;
            out.path = ch.target_path == "rotation" ? CameraChannel::Path::Rotation : CameraChannel::Path::Translation;
            const bool rotation = out.path == CameraChannel::Path::Rotation;
            out.curve = readAnimationCurve(check, model, a, ch.sampler, rotation ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                                           rotation ? 4 : 3, rotation, where);
            camera.channels.push_back(std::move(out));
        }
    }
    if (camera.channels.empty()) return;
    const tinygltf::Node& n = model.nodes[size_t(node)];
    if (n.translation.size() == 3) camera.translation = glm::dvec3(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4) camera.rotation = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
    if (n.scale.size() == 3) camera.scale = glm::dvec3(n.scale[0], n.scale[1], n.scale[2]);
}

// Each mesh node that is not a prop is a film (in node order, as the loader's PolygonSoup::films);
// its extras.bubble may set the keys of kFilmSettingKeys for it.
void readFilms(const gltf::Validator& check, const tinygltf::Model& model, SceneSettings& s) {
    std::vector<int> nodes;
    for (const auto& [node, world] : gltf::worldTransforms(check, model)) {
        const std::string where = "nodes[" + std::to_string(node) + "]";
        if (model.nodes[size_t(node)].mesh >= 0 && !gltf::isProp(check, model.nodes[size_t(node)], where)) nodes.push_back(node);
    }
    std::sort(nodes.begin(), nodes.end());
    for (int node : nodes) {
        const tinygltf::Node& n = model.nodes[size_t(node)];
        SceneFilm film{node, n.name, {}};
        const auto original = nlohmann::json::parse(n.extras_json_string, nullptr, false);
        if (original.is_object() && original.contains("bubble") && original["bubble"].is_object()) {
            for (const auto& item : original["bubble"].items()) {
                const std::string& key = item.key();
                const nlohmann::json& v = item.value();
                const std::string where = "nodes[" + std::to_string(node) + "].extras.bubble." + key;
                if (key == gltf::kPropKey) continue; // gltf::isProp's
                const auto row = std::find_if(std::begin(kFilmSettings), std::end(kFilmSettings),
                                              [&](const FilmSetting& r) { return key == r.key; });
                if (row == std::end(kFilmSettings)) {
                    std::string keys;
                    for (const FilmSetting& r : kFilmSettings) keys += std::string(keys.empty() ? "" : ", ") + r.key;
                    check.fail(where, "is not a setting a film may have of its own (a film sets " + keys + " and " + gltf::kPropKey +
                                          "; the others are the scene's, in scene.extras.bubble)");
                }
                if (!v.is_number()) check.fail(where, "must be a number, not " + v.dump());
                if (const std::string problem = settingProblem(settingRange(key), v.get<double>()); !problem.empty())
                    check.fail(where, problem);
                film.overrides.*(row->member) = v.get<double>();
            }
        }
        const double low = film.overrides.thickness_min_nm.value_or(s.fluid.thickness_min_nm);
        const double high = film.overrides.thickness_max_nm.value_or(s.fluid.thickness_max_nm);
        if (low > high)
            check.fail("nodes[" + std::to_string(node) + "].extras.bubble", "the film's thickness_min_nm " + std::to_string(low) +
                                                                              " is above its thickness_max_nm " + std::to_string(high));
        s.films.push_back(std::move(film));
    }
}

// `path` names the file in messages; the environment image resolves against `base_dir`.
SceneSettings readSettings(const std::string& path, const tinygltf::Model& model, const std::string& base_dir,
                           const GltfReadOptions& options) {
    gltf::Validator check(path, model);
    SceneSettings s;
    for (const auto& [node, world] : gltf::worldTransforms(check, model)) {
        const tinygltf::Node& n = model.nodes[size_t(node)];
        const std::string node_name = "nodes[" + std::to_string(node) + "]";
        if (n.camera >= 0 && size_t(n.camera) >= model.cameras.size())
            check.fail(node_name, "camera " + std::to_string(n.camera) + " does not exist (" + std::to_string(model.cameras.size()) +
                                      " cameras)");
        if (!s.camera && n.camera >= 0 && model.cameras[size_t(n.camera)].type == "perspective") {
            const glm::dvec3 position(world * glm::dvec4(0, 0, 0, 1));
            const glm::dvec3 view_axis(world * glm::dvec4(0, 0, -1, 0));
            if (!(glm::length(view_axis) > 1e-12)) check.fail(node_name, "the camera's transform has no view direction (a scale of 0?)");
            // The flags' ranges: --camera-position's for the place, --fov's (degrees) for yfov.
            for (int k = 0; k < 3; ++k)
                if (const std::string problem = settingProblem(settingRange("camera"), position[k]); !problem.empty())
                    check.fail(node_name, "the camera's position " + std::string(1, "xyz"[k]) + " = " + problem);
            const glm::dvec3 forward = glm::normalize(view_axis);
            const double yfov = model.cameras[size_t(n.camera)].perspective.yfov;
            if (const std::string problem = settingProblem(settingRange("fov"), glm::degrees(yfov)); !problem.empty())
                check.fail("cameras[" + std::to_string(n.camera) + "].perspective.yfov",
                           settingNumber(yfov) + " rad: " + problem + " (as --fov)");
            s.camera = SceneCamera{glm::vec3(position), glm::vec3(forward), float(yfov)};
            readCameraAnimation(check, model, node, *s.camera);
            if (s.camera->animated()) {
                const glm::dmat4 local = glm::translate(glm::dmat4(1.0), s.camera->translation) * glm::mat4_cast(s.camera->rotation) *
                                         glm::scale(glm::dmat4(1.0), s.camera->scale);
                s.camera->parent = world * glm::inverse(local);
            }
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
        // Read from the original JSON: tinygltf leaves out null values and empty objects, and
        // casts integers to int (a seed of 2^63 became 0).
        const auto original = nlohmann::json::parse(scene.extras_json_string, nullptr, false);
        if (original.is_object() && original.contains("bubble")) {
            const nlohmann::json& b = original["bubble"];
            if (!b.is_object()) check.fail("scene.extras.bubble", "must be an object");
            auto setting = [&](const nlohmann::json& v, const std::string& where, const char* key) {
                if (!v.is_number()) check.fail(where, "must be a number, not " + v.dump());
                const std::string problem = settingProblem(settingRange(key), v.get<double>());
                if (!problem.empty()) check.fail(where, problem);
                return v.get<double>();
            };
            auto flag = [&](const nlohmann::json& v, const std::string& where) {
                if (!v.is_boolean()) check.fail(where, "must be true or false, not " + v.dump());
                return v.get<bool>();
            };
            for (const auto& item : b.items()) {
                const std::string& key = item.key(); // a name, not a structured binding: lambdas below capture it
                const nlohmann::json& v = item.value();
                const std::string where = "scene.extras.bubble." + key;
                if (v.is_null()) check.fail(where, "is null; give a value or leave the key out");
                FluidParams& f = s.fluid;
                if (key == "resolution") {
                    f.resolution = uint32_t(setting(v, where, "resolution"));
                    s.has_resolution = true;
                } else if (auto row = std::find_if(std::begin(kPhysicsSettings), std::end(kPhysicsSettings),
                                                   [&](const PhysicsSetting& r) { return key == r.key; });
                           row != std::end(kPhysicsSettings)) {
                    f.*(row->member) = setting(v, where, row->key);
                } else if (key == "model") {
                    const auto model = v.is_string() ? filmModelNamed(v.get<std::string>()) : std::nullopt;
                    if (!model) check.fail(where, "must be \"chemomechanical\" or \"stam\"");
                    f.model = *model;
                } else if (key == "seed") f.seed = uint64_t(setting(v, where, "seed"));
                else if (key == "exposure") s.exposure = float(setting(v, where, "exposure"));
                else if (key == "maccormack") f.maccormack = flag(v, where);
                else if (key == "uniform_surfactant") f.uniform_surfactant = flag(v, where);
                else if (key == "environment") {
                    if (!v.is_string() || v.get<std::string>().empty()) check.fail(where, "must be an image file name");
                    // A file the scene names: the scene folder's rule, as for its buffers.
                    const std::filesystem::path image(v.get<std::string>());
                    std::string problem;
                    s.environment = fileInsideFolder((std::filesystem::path(base_dir) / image).string(), base_dir,
                                                     options.allow_outside_uris, problem);
                    if (s.environment.empty()) check.fail(where, "'" + image.string() + "' " + problem);
                }
                else if (key == "burst_at") {
                    if (!v.is_array() || v.size() != 3) check.fail(where, "must be [x, y, z], a point in the scene");
                    glm::dvec3 at;
                    for (int k = 0; k < 3; ++k) at[k] = setting(v[size_t(k)], where + "[" + std::to_string(k) + "]", "burst_at");
                    s.burst.at = at;
                } else if (key == "burst_time") s.burst.time = setting(v, where, "burst_time");
                else if (key == "burst_slowdown") s.burst.slowdown = setting(v, where, "burst_slowdown");
                else if (key == "droplets") s.burst.droplets = flag(v, where);
                else if (key == "shape_dynamics") s.shape_dynamics = flag(v, where);
                else if (key == "thickness_min_nm") f.thickness_min_nm = setting(v, where, "thickness_min_nm");
                else if (key == "thickness_max_nm") f.thickness_max_nm = setting(v, where, "thickness_max_nm");
                else s.warnings.push_back(path + ": " + where + " is not a bubble setting (ignored)");
            }
            if (s.fluid.thickness_min_nm > s.fluid.thickness_max_nm)
                check.fail("scene.extras.bubble", "thickness_min_nm " + std::to_string(s.fluid.thickness_min_nm) +
                                                      " is above thickness_max_nm " + std::to_string(s.fluid.thickness_max_nm));
        }
    }
    readFilms(check, model, s);
    return s;
}

} // namespace

std::string savedScenePath(const std::string& path) {
    const std::filesystem::path p(path);
    return (p.parent_path() / (p.stem().string() + ".saved" + p.extension().string())).string();
}

void saveSceneWithSettings(const std::string& path, const std::string& out, const SavedSettings& settings) {
    const std::string bytes = readInputFile(path, "a glTF file");
    const bool glb = bytes.size() >= 20 && bytes.compare(0, 4, "glTF") == 0;
    std::string json_text = bytes, bin;
    if (glb) { // header, then the JSON chunk, then (optionally) the BIN chunk
        uint32_t json_length = 0;
        std::memcpy(&json_length, bytes.data() + 12, 4);
        if (20 + size_t(json_length) > bytes.size()) throw InputError(path + ": its JSON chunk runs past the end of the file");
        json_text = bytes.substr(20, json_length);
        if (20 + size_t(json_length) + 8 <= bytes.size()) {
            uint32_t bin_length = 0;
            std::memcpy(&bin_length, bytes.data() + 20 + json_length, 4);
            bin = bytes.substr(20 + json_length + 8, bin_length);
        }
    }
    nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
    if (!doc.is_object()) throw InputError(path + ": not a glTF document");
    const FluidParams& f = settings.fluid;
    nlohmann::json b = nlohmann::json::object();
    b["model"] = filmModelName(f.model);
    b["resolution"] = f.resolution;
    for (const PhysicsSetting& row : kPhysicsSettings)
        if (f.*(row.member) >= 0) b[row.key] = f.*(row.member); // negative: the model's default, left to it
    b["seed"] = f.seed;
    b["thickness_min_nm"] = f.thickness_min_nm;
    b["thickness_max_nm"] = f.thickness_max_nm;
    b["uniform_surfactant"] = f.uniform_surfactant;
    b["maccormack"] = f.maccormack;
    b["exposure"] = settings.exposure;
    b["burst_slowdown"] = settings.burst.slowdown;
    b["droplets"] = settings.burst.droplets;
    if (!doc.contains("scenes") || !doc["scenes"].is_array() || doc["scenes"].empty()) doc["scenes"] = {{{"nodes", nlohmann::json::array()}}};
    const size_t scene = doc.value("scene", 0);
    if (scene >= doc["scenes"].size()) throw InputError(path + ": scene " + std::to_string(scene) + " does not exist");
    nlohmann::json& extras = doc["scenes"][scene]["extras"];
    if (!extras.is_object()) extras = nlohmann::json::object();
    const nlohmann::json before = extras.value("bubble", nlohmann::json::object());
    for (const char* kept : {"environment", "shape_dynamics"}) // not the viewer's to change
        if (before.contains(kept)) b[kept] = before[kept];
    extras["bubble"] = b;
    writeFileAtomically(out, glb ? glbBytes(doc.dump(), bin) : doc.dump(2) + "\n");
}

double SceneCamera::duration() const {
    double end = 0;
    for (const CameraChannel& c : channels) end = std::max(end, c.curve.end());
    return end;
}

SceneCamera SceneCamera::at(double seconds) const {
    if (!animated()) return *this;
    glm::dvec3 t = translation;
    glm::dquat r = rotation;
    for (const CameraChannel& c : channels) {
        const std::vector<double> v = c.curve.at(seconds);
        if (c.path == CameraChannel::Path::Translation) t = glm::dvec3(v[0], v[1], v[2]);
        else r = glm::dquat(v[3], v[0], v[1], v[2]);
    }
    if (!(glm::length(r) > 1e-12)) r = rotation;
    const glm::dmat4 world = parent * glm::translate(glm::dmat4(1.0), t) * glm::mat4_cast(glm::normalize(r)) * glm::scale(glm::dmat4(1.0), scale);
    SceneCamera out = *this;
    out.position = glm::vec3(world * glm::dvec4(0, 0, 0, 1));
    const glm::dvec3 axis(world * glm::dvec4(0, 0, -1, 0));
    if (glm::length(axis) > 1e-12) out.forward = glm::vec3(glm::normalize(axis));
    return out;
}

std::optional<FilmModel> filmModelNamed(const std::string& name) {
    for (FilmModel m : {FilmModel::Chemomechanical, FilmModel::Stam})
        if (name == filmModelName(m)) return m;
    return std::nullopt;
}

SceneFile loadSceneFile(const std::string& path, const GltfReadOptions& options) {
    const tinygltf::Model model = gltf::readModelFile(path, options);
    PolygonSoup soup = gltf::buildSoup(path, model); // validates the scene graph first
    return {std::move(soup), readSettings(path, model, gltf::sceneFolder(path), options)};
}

SceneFile sceneFileFromMemory(const std::string& name, const unsigned char* data, size_t size,
                              const std::string& base_dir, const GltfReadOptions& options) {
    const tinygltf::Model model = gltf::readModel(name, base_dir, data, size, options);
    PolygonSoup soup = gltf::buildSoup(name, model);
    return {std::move(soup), readSettings(name, model, base_dir, options)};
}

} // namespace bubble
