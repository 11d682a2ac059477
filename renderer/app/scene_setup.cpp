#include "app/scene_setup.h"

#include <cstdio>

namespace bubble {

const OptionSpec kAllowOutsideUrisOption{"--allow-outside-uris", "",
                                          "let the scene read buffers and images outside its folder"};

SceneFile loadSceneWithWarnings(const std::string& scene, const ParsedArgs& args) {
    GltfReadOptions options;
    options.allow_outside_uris = args.has("--allow-outside-uris");
    SceneFile file = loadSceneFile(scene, options);
    for (const auto& w : file.settings.warnings) std::fprintf(stderr, "bubble: warning: %s\n", w.c_str());
    return file;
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
