#pragma once
// What a glTF scene file says besides geometry: the camera (first camera node), the sun
// (first directional light of KHR_lights_punctual), the film (KHR_materials_iridescence:
// iridescenceIor, thickness minimum and maximum) and bubble's own settings in the scene's
// extras under the key "bubble". Everything is optional with defaults.
#include "fluid/fluid_params.h"
#include "scene/gltf_loader.h"

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace bubble {

struct SceneCamera {
    glm::vec3 position;
    glm::vec3 forward; // unit
    float yfov;        // radians
};

struct SceneSettings {
    std::optional<SceneCamera> camera;
    std::optional<glm::vec3> sun_direction; // towards the light
    float sun_intensity = 1.0f;
    double film_ior = 1.33;
    FluidParams fluid;      // thickness range from the iridescence material, the rest from extras
    float exposure = 1.0f;
    std::string environment;     // equirectangular image, resolved against the scene's folder
    bool has_resolution = false; // the file chose the fluid resolution
    std::vector<std::string> warnings; // unknown keys
};

// A scene file read once: its geometry and its settings from the same validated model.
struct SceneFile {
    PolygonSoup soup;
    SceneSettings settings;
};

// Throws InputError naming the file and the object or key on anything wrong.
SceneFile loadSceneFile(const std::string& path, const GltfReadOptions& options = {});
// The same from bytes in memory (the fuzz target's entry).
SceneFile sceneFileFromMemory(const std::string& name, const unsigned char* data, size_t size,
                              const std::string& base_dir, const GltfReadOptions& options = {});

} // namespace bubble
