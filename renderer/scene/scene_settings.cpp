#include "scene/scene_settings.h"

#include "scene/gltf_model.h"

#include <cmath>
#include <filesystem>

namespace bubble {

SceneSettings loadSceneSettings(const std::string& path) {
    const tinygltf::Model model = gltf::readModelFile(path);
    gltf::Validator check(path, model);
    SceneSettings s;
    for (const auto& [node, world] : gltf::worldTransforms(check, model)) {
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
