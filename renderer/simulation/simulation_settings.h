#pragma once
// What a simulation is made of, as every client gives it (the command line's flags, the Python
// module's keyword arguments): the scene file and, over the scene's own settings, values of the
// one settings table (scene/scene_settings.h, ranges in scene/setting_ranges.h) by key.
#include "burst/burst_params.h"
#include "fluid/fluid_params.h"
#include "render/bubble_renderer.h"
#include "scene/input_error.h"
#include "scene/scene_settings.h"
#include "vk/context.h"

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace bubble {

// A value outside its setting's range: names the setting (as the caller knows it), the value and
// the range.
class SettingError : public InputError {
public:
    SettingError(std::string name, double value, const std::string& problem)
        : InputError(name + ": " + problem), name_(std::move(name)), value_(value) {}
    const std::string& name() const { return name_; }
    double value() const { return value_; }

private:
    std::string name_;
    double value_;
};

// The numeric settings a simulation takes by key: every row of kPhysicsSettings, then these.
inline constexpr const char* kSimulationKeys[] = {"resolution", "seed", "residual", "thickness_min_nm", "thickness_max_nm",
                                                  "burst_time", "burst_slowdown", "squash"};
// True for a key of kPhysicsSettings or kSimulationKeys.
bool isSimulationKey(std::string_view key);

struct SimulationSettings {
    std::string scene;                // a glTF file (.gltf, .glb)
    bool allow_outside_uris = false;  // let it read buffers and images outside its folder
    // Over the scene's settings, by key (isSimulationKey); set them with set(), which checks the range.
    std::map<std::string, double, std::less<>> values;
    std::optional<FilmModel> model;
    bool seed_faithful = false;                      // the seed paper's passive density (Stam's model)
    std::optional<bool> maccormack, uniform_surfactant; // unset: the scene's
    std::optional<glm::dvec3> burst_at;              // world coordinates
    // The glTF animation that moves the scene's meshes, by name or index, or "none"; unset: the
    // scene's first that moves one. Played in simulated time, looped.
    std::optional<std::string> animation;
    bool droplets = true;                            // the burst's rim sheds droplets
    bool burst = true;                               // false: the flow alone, never bursting
    // The bubble's shape with dynamics of its own (film_shapes.h); unset: the scene's. A start
    // squashed by values["squash"], and a push along the normal at the surface point nearest
    // poke_at (world coordinates) at poke_speed m/s (inwards), need it on.
    std::optional<bool> shape_dynamics;
    std::optional<glm::dvec3> poke_at;
    double poke_speed = 0;
    // The resolution where neither `values` nor the scene gives one; unset: FluidParams's.
    std::optional<uint32_t> default_resolution;
    bool cpu = false;  // the CPU reference instead of the GPU solver
    vk::ContextOptions device;
    // Refused (InputError) when estimated over this, with the images the client will make
    // (pixels, given the patches and the resolution) and a surface tessellated `tessellation`
    // quads a patch side (0: none).
    double max_memory_bytes = 8e9;
    std::function<uint64_t(uint32_t patches, uint32_t resolution)> image_pixels;
    uint32_t tessellation = 0;
    // How messages name a setting: its key, or what the client calls it (the command line: its flag).
    using Naming = std::function<std::string(std::string_view key)>;
    Naming name = [](std::string_view key) { return std::string(key); };
    // Warnings (the scene's unknown keys, settings the model ignores); default: stderr.
    std::function<void(const std::string&)> warn;

    // values[key] = value, checked against the key's range (SettingError); std::out_of_range
    // for a key that is not a simulation's.
    void set(std::string_view key, double value);
    void warning(const std::string& text) const;
};

// The scene's flow and burst settings with `settings` over them, checked as a whole (a film of
// some volume, a burst time with a place); warnings for settings the model ignores.
FluidParams resolveFluidParams(const SimulationSettings& settings, const SceneSettings& scene);
BurstParams resolveBurstParams(const SimulationSettings& settings, const SceneSettings& scene);
// Whether the shape moves by itself: the setting, or the scene's; InputError for a squash or a
// poke without it.
bool resolveShapeDynamics(const SimulationSettings& settings, const SceneSettings& scene);

// The scene file read once (geometry and settings), its warnings given to settings.warn.
SceneFile loadScene(const SimulationSettings& settings);

// What a run's outputs record of it (frame metadata, simulate's stats): the bubble version,
// the scene, the model, the seed and every physics setting as the run resolved them.
// `bubble_size_m`: the surface's extent, for the air friction's default.
nlohmann::json runRecord(const std::string& scene, const FluidParams& params, double bubble_size_m);
// The same as text attributes of an image (EXR header, PNG text chunks), "bubble:" keys, with
// the frame's number and simulated time.
std::vector<std::pair<std::string, std::string>> frameMetadata(const nlohmann::json& run, int frame, double time_s);

// What a run will hold, estimated before any of it is allocated: refused (InputError) over
// `limit_bytes`, with the estimate and its parts in the message.
struct MemoryEstimate {
    uint64_t image_pixels = 0;      // offscreen targets and readback
    uint64_t fluid_cells = 0;       // patches x (n + 2)^2, every buffer and level included
    uint64_t surface_vertices = 0;  // tessellated limit surface
    void check(double limit_bytes, const SimulationSettings::Naming& name) const;
};

FilmLuts sceneFilmLuts(const SceneSettings& scene);
void applySceneLighting(const SceneSettings& scene, RenderSettings& settings);
// The scene's camera, or one framing the bubble.
OrbitCamera sceneCamera(const SceneSettings& scene, const std::vector<glm::vec3>& surface_vertices);

} // namespace bubble
