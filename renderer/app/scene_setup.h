#pragma once
// What `view` and `render` both take from a scene file: settings (warnings printed), the film
// tables for its film, the light and exposure, and the camera (the file's, or one framing the
// bubble).
#include "app/cli.h"
#include "film/film_lut.h"
#include "render/bubble_renderer.h"
#include "scene/scene_settings.h"

namespace bubble {

// The option every command that reads a scene takes.
extern const OptionSpec kAllowOutsideUrisOption;

// The scene file read once (geometry and settings), its warnings printed; honours
// --allow-outside-uris.
SceneFile loadSceneWithWarnings(const std::string& scene, const ParsedArgs& args);
FilmLuts sceneFilmLuts(const SceneSettings& scene);
void applySceneLighting(const SceneSettings& scene, RenderSettings& settings);
OrbitCamera sceneCamera(const SceneSettings& scene, const std::vector<glm::vec3>& surface_vertices);

} // namespace bubble
