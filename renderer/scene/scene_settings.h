#pragma once
// What a glTF scene file says besides geometry: the camera (first camera node), the sun
// (first directional light of KHR_lights_punctual), the film (KHR_materials_iridescence:
// iridescenceIor, thickness minimum and maximum) and bubble's own settings in the scene's
// extras under the key "bubble". Everything is optional with defaults.
#include "burst/burst_params.h"
#include "fluid/fluid_params.h"
#include "scene/gltf_animation.h"
#include "scene/gltf_loader.h"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <optional>
#include <string>
#include <vector>

namespace bubble {

// The flow's numeric settings that a scene's extras.bubble and the flags of simulate, render,
// export and view share: one row each (its range is in setting_ranges.h under the same key).
struct PhysicsSetting {
    const char* key;     // extras.bubble key; the flag is "--" + key with '_' as '-'
    double FluidParams::*member;
    const char* value;   // the flag's value name
    const char* help;
};
inline constexpr PhysicsSetting kPhysicsSettings[] = {
    {"metres_per_unit", &FluidParams::metres_per_unit, "M", "metres per scene unit (default 0.05: a scene unit of 5 cm, the cube's bubble 10 cm across)"},
    {"surfactant", &FluidParams::surfactant, "MOL_PER_M2", "mean surfactant concentration G0, mol/m^2 (default 1e-6; initially G0 everywhere, or G0 h / h_mean with --proportional-surfactant)"},
    {"temperature", &FluidParams::temperature, "K", "temperature, K (default 298.15)"},
    {"viscosity", &FluidParams::viscosity, "M2_PER_S", "kinematic viscosity of the film, m^2/s (default 1e-4; stam: 5e-7)"},
    {"gravity", &FluidParams::gravity, "M_PER_S2", "gravity along the scene's -y, m/s^2 (default 9.81; stam: 0.05)"},
    {"air_friction", &FluidParams::air_friction, "KG_PER_M2_S", "air friction, kg/(m^2 s) (default 2 rho_air sqrt(nu_air U / L), L the bubble's size)"},
    {"air_flow", &FluidParams::air_flow, "M_PER_S", "RMS speed of the ambient air flow, m/s (default 0.03; 0 turns it off)"},
    {"air_scale", &FluidParams::air_scale, "M", "eddy size of the air flow, m (default 0.03)"},
    {"evaporation", &FluidParams::evaporation, "NM_PER_S", "evaporation, nm/s (default 0)"},
    {"rupture_nm", &FluidParams::rupture_nm, "NM", "rupture thickness, nm (default 10; 0: never)"},
    {"dt", &FluidParams::dt, "S", "time step, s (default 1/60)"},
    {"drainage", &FluidParams::drainage, "D", "stam: h^3 drainage rate, scene units/s (default 0.02)"},
    {"buoyancy", &FluidParams::buoyancy, "B", "stam: buoyancy per unit relative thickness excess (default 0.5)"},
};

// "chemomechanical" or "stam"; nullopt for anything else.
std::optional<FilmModel> filmModelNamed(const std::string& name);

// One animated property of the camera's node (a glTF animation channel).
struct CameraChannel {
    enum class Path { Translation, Rotation } path = Path::Translation;
    AnimationCurve curve;
};

struct SceneCamera {
    glm::vec3 position;
    glm::vec3 forward; // unit
    float yfov;        // radians
    // Its node's animation (translation and rotation channels of every animation that moves it),
    // over the node's own translation, rotation and scale under its parents' (fixed) transform.
    std::vector<CameraChannel> channels;
    glm::dmat4 parent{1.0};
    glm::dvec3 translation{0.0}, scale{1.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    bool animated() const { return !channels.empty(); }
    double duration() const; // the last keyframe's time
    // Where it is and looks `seconds` into the animation (held before the first key and after
    // the last); the still camera without channels.
    SceneCamera at(double seconds) const;
};

// The settings a film (a mesh node's extras.bubble) may have apart from the scene's; every
// other key is the scene's alone (the flow's step, grid and model are one for all films).
struct FilmSetting {
    const char* key; // as the scene's extras.bubble key of the same name, with its range
    std::optional<double> FilmOverrides::*member;
};
inline constexpr FilmSetting kFilmSettings[] = {
    {"thickness_min_nm", &FilmOverrides::thickness_min_nm},
    {"thickness_max_nm", &FilmOverrides::thickness_max_nm},
    {"surfactant", &FilmOverrides::surfactant},
    {"evaporation", &FilmOverrides::evaporation},
};

// A film of the scene: one mesh node that is not a prop, in node order.
struct SceneFilm {
    int node = -1;
    std::string name;
    FilmOverrides overrides; // first_patch is the grid's, set where the grid is built
};

struct SceneSettings {
    std::optional<SceneCamera> camera;
    std::optional<glm::vec3> sun_direction; // towards the light
    float sun_intensity = 1.0f;
    double film_ior = 1.33;
    FluidParams fluid;      // thickness range from the iridescence material, the rest from extras
    BurstParams burst;      // burst_at, burst_time, burst_slowdown, droplets
    float exposure = 1.0f;
    std::string environment;     // equirectangular image, resolved against the scene's folder
    bool has_resolution = false; // the file chose the fluid resolution
    bool shape_dynamics = false; // the bubble's shape moves by itself (simulation/film_shapes.h)
    std::vector<SceneFilm> films;      // empty for a file without nodes (one film)
    std::vector<std::string> warnings; // unknown keys
};

// A scene file read once: its geometry and its settings from the same validated model.
struct SceneFile {
    PolygonSoup soup;
    SceneSettings settings;
};

// The settings a run ended with, as a scene's extras.bubble (the keys readSettings takes).
struct SavedSettings {
    FluidParams fluid;
    BurstParams burst;
    float exposure = 1.0f;
};
// Writes a copy of scene `path` (.gltf or .glb) to `out` with its extras.bubble replaced by
// `settings` (out beside the original keeps relative URIs working). Atomic; InputError when the
// scene cannot be read back.
void saveSceneWithSettings(const std::string& path, const std::string& out, const SavedSettings& settings);
// Where the viewer saves: beside the scene, "NAME.saved.gltf" (or .glb).
std::string savedScenePath(const std::string& path);

// Throws InputError naming the file and the object or key on anything wrong.
SceneFile loadSceneFile(const std::string& path, const GltfReadOptions& options = {});
// The same from bytes in memory (the fuzz target's entry).
SceneFile sceneFileFromMemory(const std::string& name, const unsigned char* data, size_t size,
                              const std::string& base_dir, const GltfReadOptions& options = {});

} // namespace bubble
