#pragma once
// The flags of the commands that read a scene, parsed into the library's SimulationSettings
// (simulation/simulation_settings.h) and the renderer's settings.
#include "app/cli.h"
#include "fluid/fluid_state.h"
#include "render/bubble_renderer.h"
#include "scene/scene_settings.h"
#include "simulation/simulation_settings.h"

#include <optional>

namespace bubble {

// Options of every command that reads a scene (functions: the commands' specs copy them
// during static initialisation, in other files).
const OptionSpec& allowOutsideUrisOption();
const OptionSpec& maxMemoryOption();

// The flow's physics, the same flags for simulate, render, export and view (scene_settings.h's
// table, --model, --thickness-nm, --seed and the solver's switches), and the burst's
// (burstOptions): a flag overrides the scene's key.
std::vector<OptionSpec> physicsOptions();
// A simulation of `scene` as the flags say (the physics and burst flags, --resolution,
// --allow-outside-uris, --max-memory-gb, --device, --cpu); messages name settings by their flags.
SimulationSettings simulationSettings(const ParsedArgs& args, const std::string& scene);
// A setting's flag: "--" + key with '_' as '-', the thickness range's --thickness-nm.
std::string flagName(std::string_view key);

// What lies around the bubble and how it is sampled (view and render): --environment IMAGE,
// --background sky|environment|none, --no-ground, --environment-rotation DEG,
// --environment-intensity X, --samples N.
// Sets them in `settings`; returns the image to load (empty: the procedural sky).
std::vector<OptionSpec> environmentOptions();
std::string applyEnvironment(const ParsedArgs& args, const SceneSettings& scene, RenderSettings& settings);

// A flag's X,Y,Z (each coordinate within the range of `range_key`); nullopt when not given.
std::optional<glm::dvec3> pointOption(const ParsedArgs& args, const std::string& flag, const char* range_key);
// The same of text `given` (what `flag` was given).
glm::dvec3 pointText(const std::string& flag, const std::string& given, const char* range_key);

// How the film bursts: --burst-at X,Y,Z, --burst-time S, --burst-slowdown F, --no-droplets
// (simulate, render and view), over the scene's keys.
std::vector<OptionSpec> burstOptions();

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
// render's and export's default resolution where the scene has none: quick on a CPU device.
constexpr uint32_t kSequenceResolution = 32;


// --max-memory-gb in bytes (default 8 GB).
double maxMemoryBytes(const ParsedArgs& args);

// A shot's camera (render): the scene's (`still`: Simulation::camera for the shot's aspect),
// following its glTF animation, unless --camera-position X,Y,Z, --camera-target X,Y,Z (default:
// the bubble's centre) or --fov DEG say otherwise.
std::vector<OptionSpec> cameraOptions();
class ShotCamera {
public:
    ShotCamera(const SceneSettings& scene, const ParsedArgs& args, const std::vector<glm::vec3>& surface_vertices, const OrbitCamera& still);
    OrbitCamera at(double seconds) const; // `seconds` into the shot

private:
    OrbitCamera still_;
    std::optional<SceneCamera> animation_;
    glm::vec3 centre_{0.0f};
    std::optional<float> fov_;
};

} // namespace bubble
