#include "simulation/simulation_settings.h"

#include "scene/setting_ranges.h"

#include <cstdio>
#include <stdexcept>

#ifndef BUBBLE_VERSION
#define BUBBLE_VERSION "unknown"
#endif

namespace bubble {

bool isSimulationKey(std::string_view key) {
    for (const PhysicsSetting& s : kPhysicsSettings)
        if (key == s.key) return true;
    for (const char* k : kSimulationKeys)
        if (key == k) return true;
    return false;
}

void SimulationSettings::set(std::string_view key, double value) {
    if (!isSimulationKey(key)) throw std::out_of_range("no setting " + std::string(key));
    if (const std::string problem = settingProblem(settingRange(key), value); !problem.empty())
        throw SettingError(name(key), value, problem);
    values.insert_or_assign(std::string(key), value);
}

void SimulationSettings::warning(const std::string& text) const {
    if (warn) warn(text);
    else std::fprintf(stderr, "bubble: warning: %s\n", text.c_str());
}

FluidParams resolveFluidParams(const SimulationSettings& settings, const SceneSettings& scene) {
    FluidParams p = scene.fluid;
    const auto& v = settings.values;
    if (settings.model) p.model = *settings.model;
    for (const PhysicsSetting& s : kPhysicsSettings)
        if (auto it = v.find(s.key); it != v.end()) p.*(s.member) = it->second;
    if (auto it = v.find("thickness_min_nm"); it != v.end()) p.thickness_min_nm = it->second;
    if (auto it = v.find("thickness_max_nm"); it != v.end()) p.thickness_max_nm = it->second;
    if (p.thickness_max_nm < p.thickness_min_nm)
        throw InputError(settings.name("thickness_max_nm") + ": the maximum " + settingNumber(p.thickness_max_nm) +
                         " is below the minimum " + settingNumber(p.thickness_min_nm));
    if (auto it = v.find("seed"); it != v.end()) p.seed = uint64_t(it->second);
    if (auto it = v.find("residual"); it != v.end()) p.residual = it->second;
    if (settings.seed_faithful) {
        if (settings.model && *settings.model != FilmModel::Stam)
            throw InputError(settings.name("seed_faithful") + ": the seed paper's film is Stam's model, not " + settings.name("model") + " " +
                             filmModelName(*settings.model));
        p.seed_faithful = true;
        p.model = FilmModel::Stam;
    }
    if (settings.maccormack) p.maccormack = *settings.maccormack;
    if (settings.uniform_surfactant) p.uniform_surfactant = *settings.uniform_surfactant;
    // A film with no liquid has nothing to flow, and no checkpoint of it could be read back.
    if (!(p.thickness_max_nm > 0))
        throw InputError((v.count("thickness_max_nm") ? settings.name("thickness_max_nm") : std::string("the scene's thickness_max_nm")) + ": " +
                         settingNumber(p.thickness_max_nm) + " nm everywhere is a film of no volume (give it a thickness above 0)");
    // A setting the run's model does not read is a mistake worth a word, not an error: scripts
    // switch the model and keep the rest.
    const bool stam = p.model == FilmModel::Stam;
    const char* only_chemomechanical[] = {"temperature", "air_friction", "air_flow", "air_scale"};
    const char* only_stam[] = {"drainage", "buoyancy"};
    for (const char* key : only_chemomechanical)
        if (stam && v.count(key))
            settings.warning(settings.name(key) + " is a setting of the chemomechanical model: Stam's model ignores it");
    for (const char* key : only_stam)
        if (v.count(key) && (!stam || p.seed_faithful))
            settings.warning(settings.name(key) + " is a setting of Stam's model: " +
                             (p.seed_faithful ? settings.name("seed_faithful") + " (no drainage, no buoyancy)" : "the chemomechanical model") +
                             " ignores it");
    if (auto it = v.find("resolution"); it != v.end()) p.resolution = uint32_t(it->second);
    else if (!scene.has_resolution && settings.default_resolution) p.resolution = *settings.default_resolution;
    return p;
}

BurstParams resolveBurstParams(const SimulationSettings& settings, const SceneSettings& scene) {
    BurstParams burst = scene.burst;
    if (settings.burst_at) burst.at = *settings.burst_at;
    if (auto it = settings.values.find("burst_time"); it != settings.values.end()) burst.time = it->second;
    if (auto it = settings.values.find("burst_slowdown"); it != settings.values.end()) burst.slowdown = it->second;
    if (!settings.droplets) burst.droplets = false;
    if (settings.values.count("burst_time") && !burst.at)
        throw InputError(settings.name("burst_time") + ": needs " + settings.name("burst_at") +
                         " X,Y,Z (or the scene's burst_at): where the film ruptures");
    return burst;
}

bool resolveShapeDynamics(const SimulationSettings& settings, const SceneSettings& scene) {
    const bool on = settings.shape_dynamics.value_or(scene.shape_dynamics);
    for (const char* key : {"squash", "poke"})
        if (!on && (key == std::string_view("poke") ? settings.poke_at.has_value() : settings.values.count(key) > 0))
            throw InputError(settings.name(key) + ": moves the bubble's own shape: needs " + settings.name("shape_dynamics") +
                             " on (or the scene's shape_dynamics)");
    return on;
}

SceneFile loadScene(const SimulationSettings& settings) {
    GltfReadOptions options;
    options.allow_outside_uris = settings.allow_outside_uris;
    SceneFile file = loadSceneFile(settings.scene, options);
    for (const auto& w : file.settings.warnings) settings.warning(w);
    return file;
}

nlohmann::json runRecord(const std::string& scene, const FluidParams& params, double bubble_size_m) {
    nlohmann::json physics = nlohmann::json::object();
    for (const PhysicsSetting& s : kPhysicsSettings) physics[s.key] = params.*(s.member);
    physics["viscosity"] = modelViscosity(params);
    physics["gravity"] = modelGravity(params);
    physics["air_friction"] = airFriction(params, bubble_size_m);
    physics["thickness_min_nm"] = params.thickness_min_nm;
    physics["thickness_max_nm"] = params.thickness_max_nm;
    physics["resolution"] = params.resolution;
    physics["uniform_surfactant"] = params.uniform_surfactant;
    physics["maccormack"] = params.maccormack;
    return {{"version", BUBBLE_VERSION}, {"scene", scene}, {"model", filmModelName(params.model)}, {"seed", params.seed},
            {"physics", physics}};
}

std::vector<std::pair<std::string, std::string>> frameMetadata(const nlohmann::json& run, int frame, double time_s) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [key, value] : run.items()) out.push_back({"bubble:" + key, value.is_string() ? value.get<std::string>() : value.dump()});
    out.push_back({"bubble:frame", std::to_string(frame)});
    char time[32];
    std::snprintf(time, sizeof time, "%.9g", time_s);
    out.push_back({"bubble:time_s", time});
    out.push_back({"Software", std::string("bubble ") + BUBBLE_VERSION});
    return out;
}

void MemoryEstimate::check(double limit_bytes, const SimulationSettings::Naming& name) const {
    // Bytes per item, measured on the cube (gpu_memory_bytes) with CPU copies and headroom.
    constexpr double kBytesPerPixel = 48, kBytesPerCell = 512, kBytesPerVertex = 96;
    const double image = double(image_pixels) * kBytesPerPixel, fluid = double(fluid_cells) * kBytesPerCell,
                 surface = double(surface_vertices) * kBytesPerVertex;
    const double total = image + fluid + surface;
    const double limit_gb = limit_bytes / 1e9;
    if (total <= limit_gb * 1e9) return;
    char text[320];
    std::snprintf(text, sizeof text,
                  "this run would need about %.1f GB (images %.1f GB, flow %.1f GB, tessellated surface %.1f GB), "
                  "over the limit of %g GB: lower %s, %s or %s, or raise %s",
                  total / 1e9, image / 1e9, fluid / 1e9, surface / 1e9, limit_gb, name("size").c_str(), name("resolution").c_str(),
                  name("tessellation").c_str(), name("max_memory_gb").c_str());
    throw InputError(text);
}

FilmLuts sceneFilmLuts(const SceneSettings& scene) {
    FilmLutParams params;
    params.ior = scene.film_ior;
    return bakeFilmLuts(Colorimetry("D65"), params);
}

void applySceneLighting(const SceneSettings& scene, RenderSettings& settings) {
    settings.exposure = scene.exposure;
    if (scene.sun_direction) settings.sun_direction = *scene.sun_direction;
    settings.sun_radiance = scene.sun_intensity;
}

OrbitCamera sceneCamera(const SceneSettings& scene, const std::vector<glm::vec3>& surface_vertices) {
    glm::vec3 centre;
    float radius;
    boundingSphere(surface_vertices, centre, radius);
    if (scene.camera) return cameraLookingFrom(scene.camera->position, scene.camera->forward, scene.camera->yfov, centre);
    return frameSphere(centre, radius);
}

} // namespace bubble
