#pragma once
// What `view` and `render` both take from a scene file: settings (warnings printed), the film
// tables for its film, the light and exposure, and the camera (the file's, or one framing the
// bubble).
#include "film/film_lut.h"
#include "render/bubble_renderer.h"
#include "scene/scene_settings.h"

namespace bubble {

SceneSettings loadSceneSettingsWithWarnings(const std::string& scene);
FilmLuts sceneFilmLuts(const SceneSettings& scene);
void applySceneLighting(const SceneSettings& scene, RenderSettings& settings);
OrbitCamera sceneCamera(const SceneSettings& scene, const std::vector<glm::vec3>& surface_vertices);

} // namespace bubble
