#pragma once
// What `view` and `render` both take from a scene file: settings (warnings printed), the film
// tables for its film, the light and exposure, and the camera (the file's, or one framing the
// bubble).
#include "app/cli.h"
#include "film/film_lut.h"
#include "fluid/fluid_state.h"
#include "render/bubble_renderer.h"
#include "scene/scene_settings.h"

#include <nlohmann/json.hpp>

#include <optional>

namespace bubble {

// Options of every command that reads a scene (functions: the commands' specs copy them
// during static initialisation, in other files).
const OptionSpec& allowOutsideUrisOption();
const OptionSpec& maxMemoryOption();

// The flow's physics, the same flags for simulate, render, export and view (scene_settings.h's
// table, --model, --thickness-nm, --seed and the solver's switches), and the scene's settings
// with them applied: a flag overrides the scene's key.
std::vector<OptionSpec> physicsOptions();
FluidParams physicsFromArgs(const ParsedArgs& args, FluidParams params);

// What lies around the bubble and how it is sampled (view and render): --environment IMAGE,
// --background sky|environment|none, --no-ground, --environment-rotation DEG,
// --environment-intensity X, --samples N.
// Sets them in `settings`; returns the image to load (empty: the procedural sky).
std::vector<OptionSpec> environmentOptions();
std::string applyEnvironment(const ParsedArgs& args, const SceneSettings& scene, RenderSettings& settings);

// What a run's outputs record of it (frame metadata, simulate's stats): the bubble version,
// the scene, the model, the seed and every physics setting as the run resolved them.
// `bubble_size_m`: the surface's extent, for the air friction's default.
nlohmann::json runRecord(const std::string& scene, const FluidParams& params, double bubble_size_m);
// The same as text attributes of an image (EXR header, PNG text chunks), "bubble:" keys, with
// the frame's number and simulated time.
std::vector<std::pair<std::string, std::string>> frameMetadata(const nlohmann::json& run, int frame, double time_s);

// A flag's X,Y,Z (each coordinate within the range of `range_key`); nullopt when not given.
std::optional<glm::dvec3> pointOption(const ParsedArgs& args, const std::string& flag, const char* range_key);

// How the film bursts: --burst-at X,Y,Z, --burst-time S, --burst-slowdown F, --no-droplets
// (simulate, render and view), over the scene's keys.
std::vector<OptionSpec> burstOptions();
BurstParams burstFromArgs(const ParsedArgs& args, BurstParams burst);

// What `render` and `export` share: a sequence of frames of the flow, each after
// --steps-per-frame steps (or as many as --fps frames a simulated second take), the first
// after --prewarm, from the scene's initial film; files numbered from --first-number.
std::vector<OptionSpec> frameSequenceOptions();
struct FrameSequence {
    int frames = 1;
    long steps_per_frame = 1;
    long prewarm = 30;
    int first_number = 0;
    std::optional<double> fps;
    // With --fps: the steps per frame that time step dt gives (once the scene's dt is known).
    void followFps(double dt);
    ShotTiming timing() const { return {uint64_t(steps_per_frame), uint64_t(prewarm), uint64_t(first_number)}; }
};
FrameSequence frameSequence(const ParsedArgs& args);
// The scene's flow settings with --resolution (default 32: quick on a CPU device) and the physics flags.
FluidParams sequenceFluidParams(const SceneSettings& scene, const ParsedArgs& args);


// What a run will hold, estimated before any of it is allocated: refused (exit 2) over
// --max-memory-gb (default 8), with the estimate and its parts in the message.
struct MemoryEstimate {
    uint64_t image_pixels = 0;      // offscreen targets and readback
    uint64_t fluid_cells = 0;       // patches x (n + 2)^2, every buffer and level included
    uint64_t surface_vertices = 0;  // tessellated limit surface
    void check(const ParsedArgs& args) const;
};

// --max-memory-gb in bytes (default 8 GB).
double maxMemoryBytes(const ParsedArgs& args);

// The scene file read once (geometry and settings), its warnings printed; honours
// --allow-outside-uris.
SceneFile loadSceneWithWarnings(const std::string& scene, const ParsedArgs& args);
FilmLuts sceneFilmLuts(const SceneSettings& scene);
void applySceneLighting(const SceneSettings& scene, RenderSettings& settings);
OrbitCamera sceneCamera(const SceneSettings& scene, const std::vector<glm::vec3>& surface_vertices);

// A shot's camera (render): the scene's, following its glTF animation, unless
// --camera-position X,Y,Z, --camera-target X,Y,Z (default: the bubble's centre) or --fov DEG
// say otherwise.
std::vector<OptionSpec> cameraOptions();
class ShotCamera {
public:
    ShotCamera(const SceneSettings& scene, const ParsedArgs& args, const std::vector<glm::vec3>& surface_vertices, float aspect);
    OrbitCamera at(double seconds) const; // `seconds` into the shot

private:
    OrbitCamera still_;
    std::optional<SceneCamera> animation_;
    glm::vec3 centre_{0.0f};
    std::optional<float> fov_;
};

} // namespace bubble
