#include "app/scene_setup.h"

#include "app/commands.h"

#include "scene/setting_ranges.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace bubble {

const OptionSpec& allowOutsideUrisOption() {
    static const OptionSpec option{"--allow-outside-uris", "", "let the scene read buffers and images outside its folder"};
    return option;
}

const OptionSpec& maxMemoryOption() {
    static const OptionSpec option{"--max-memory-gb", "G", "refuse runs estimated to need more memory than this (default 8)"};
    return option;
}

// --steps-per-frame's range, which --fps's steps a frame obey too.
constexpr long kMaxStepsPerFrame = 100000;

std::vector<OptionSpec> frameSequenceOptions() {
    return {
        {"--frames", "N", "number of frames (default 1)"},
        {"--steps-per-frame", "K", "flow steps between frames (default 1)"},
        {"--fps", "F", "frames per simulated second instead: the steps between frames follow from --dt"},
        {"--first-number", "N", "the first frame's number in file names (default 0; studios use 1 or 1001)"},
        {"--prewarm", "K", "flow steps before the first frame (default 30)"},
        {"--resolution", "N", "fluid cells per patch side (default 32 here, to stay quick on a CPU device)"},
    };
}

std::vector<OptionSpec> physicsOptions() {
    std::vector<OptionSpec> options = {
        {"--model", "NAME", "chemomechanical (default: surfactant, Marangoni, air) or stam (incompressible, drained)"},
        {"--thickness-nm", "MIN:MAX", "initial thickness range, nm (one value: a uniform film; default the scene's)"},
        {"--seed", "S", "seed of the initial thickness and the air flow (default 1)"},
    };
    for (const PhysicsSetting& s : kPhysicsSettings) options.push_back({settingFlag(s.key), s.value, s.help});
    options.push_back({"--residual", "R", "relative residual of the pressure or surfactant solve (default 1e-3)"});
    options.push_back({"--uniform-surfactant", "", "start with G0 everywhere, a surface saturated from the solution (the default)"});
    options.push_back({"--proportional-surfactant", "", "start with G0 h / h_mean instead (a dilute solution: G / h uniform)"});
    options.push_back({"--maccormack", "", "MacCormack advection with a limiter, sharper bands (the default)"});
    options.push_back({"--semi-lagrangian", "", "plain semi-Lagrangian advection instead (smoother, cheaper)"});
    options.push_back({"--seed-faithful", "", "the seed paper's passive density (stam, no drainage, no buoyancy)"});
    options.push_back({"--animation", "NAME|INDEX|none", "the scene's glTF animation that moves its meshes, played in simulated time and looped; the film thins where it stretches (default the first that moves one; none: still)"});
    options.push_back({"--shape-dynamics", "on|off", "a closed bubble's shape moves by itself: surface tension against the air inside and out (default: the scene's, else off)"});
    options.push_back({"--squash", "F", "with shape dynamics: start squashed to F times the height along y at equal volume, and let go"});
    options.push_back({"--poke", "X,Y,Z,SPEED", "with shape dynamics: push the surface in along its normal at the point nearest X,Y,Z (world coordinates) at SPEED m/s [-10 to 10]"});
    return options;
}

std::string flagName(std::string_view key) {
    if (key == "thickness_min_nm" || key == "thickness_max_nm") return "--thickness-nm";
    return settingFlag(key);
}

SimulationSettings simulationSettings(const ParsedArgs& args, const std::string& scene) {
    SimulationSettings s;
    s.scene = scene;
    s.name = flagName;
    s.allow_outside_uris = args.has("--allow-outside-uris");
    s.max_memory_bytes = maxMemoryBytes(args);
    s.cpu = args.has("--cpu");
    s.device = contextOptions(args);
    if (auto model = args.get("--model")) {
        const auto named = filmModelNamed(*model);
        if (!named) throw UsageError("--model: '" + *model + "' is not chemomechanical or stam");
        s.model = *named;
    }
    // Each flag is checked against its range as it is read (ParsedArgs::setting).
    for (const PhysicsSetting& p : kPhysicsSettings)
        if (args.has(settingFlag(p.key))) s.values[p.key] = args.setting(p.key, 0.0);
    for (const char* key : kSimulationKeys) // the thickness range is --thickness-nm's, below
        if (args.has(settingFlag(key))) s.values[key] = args.setting(key, 0.0);
    if (auto range = args.get("--thickness-nm")) {
        const size_t colon = range->find(':');
        char* end = nullptr;
        const double low = std::strtod(range->c_str(), &end);
        const bool low_ok = end != range->c_str() && (colon == std::string::npos ? *end == '\0' : size_t(end - range->c_str()) == colon);
        double high = low;
        bool high_ok = true;
        if (colon != std::string::npos) {
            const char* text = range->c_str() + colon + 1;
            high = std::strtod(text, &end);
            high_ok = end != text && *end == '\0';
        }
        if (!low_ok || !high_ok) throw UsageError("--thickness-nm: '" + *range + "' is not MIN:MAX or one thickness in nm");
        for (double v : {low, high})
            if (const std::string problem = settingProblem(settingRange("thickness_min_nm"), v); !problem.empty())
                throw UsageError("--thickness-nm: " + problem);
        s.values["thickness_min_nm"] = low;
        s.values["thickness_max_nm"] = high;
    }
    s.seed_faithful = args.has("--seed-faithful");
    s.animation = args.get("--animation");
    if (args.has("--maccormack") && args.has("--semi-lagrangian"))
        throw UsageError("--maccormack and --semi-lagrangian: give one advection");
    if (args.has("--uniform-surfactant") && args.has("--proportional-surfactant"))
        throw UsageError("--uniform-surfactant and --proportional-surfactant: give one initial surfactant");
    if (args.has("--maccormack")) s.maccormack = true;
    if (args.has("--semi-lagrangian")) s.maccormack = false;
    if (args.has("--uniform-surfactant")) s.uniform_surfactant = true;
    if (args.has("--proportional-surfactant")) s.uniform_surfactant = false;
    s.burst_at = pointOption(args, "--burst-at", "burst_at");
    if (auto shape = args.get("--shape-dynamics")) {
        if (*shape != "on" && *shape != "off") throw UsageError("--shape-dynamics: '" + *shape + "' is not on or off");
        s.shape_dynamics = *shape == "on";
    }
    if (auto poke = args.get("--poke")) {
        const size_t comma = poke->rfind(',');
        char* end = nullptr;
        const char* speed = poke->c_str() + (comma == std::string::npos ? 0 : comma + 1);
        s.poke_speed = std::strtod(speed, &end);
        if (std::count(poke->begin(), poke->end(), ',') != 3 || end == speed || *end != '\0')
            throw UsageError("--poke: '" + *poke + "' is not X,Y,Z,SPEED (a world point and a speed in m/s)");
        if (const std::string problem = settingProblem(settingRange("poke_speed"), s.poke_speed); !problem.empty())
            throw UsageError("--poke: its speed " + problem);
        s.poke_at = pointText("--poke", poke->substr(0, comma), "poke_at");
    }
    s.droplets = !args.has("--no-droplets");
    return s;
}

std::vector<OptionSpec> burstOptions() {
    return {
        {"--burst-at", "X,Y,Z", "the film ruptures at the surface point nearest this one (world coordinates)"},
        {"--burst-time", "S", "...this many simulated seconds into the run (default 0)"},
        {"--burst-slowdown", "F", "frames show a burst this many times slower than it happens (default 250: a bubble of 5 cm radius in about 2 s)"},
        {"--no-droplets", "", "the rim sheds no droplets"},
    };
}

std::vector<OptionSpec> environmentOptions() {
    return {
        {"--environment", "IMAGE", "equirectangular HDR image (.hdr, .exr) for background and reflections (default: the scene's, or the built-in sky)"},
        {"--background", "KIND", "sky (the built-in one), environment (the image) or none: transparent, alpha the film's coverage (default: the image if there is one)"},
        {"--no-ground", "", "the built-in sky without its floor and pillars"},
        {"--environment-rotation", "DEG", "turn the environment about the vertical (default 0)"},
        {"--environment-intensity", "X", "scale its radiance (default 1)"},
        {"--sun-from-environment", "", "the sun's direction and colour from the environment image's brightest region"},
        {"--samples", "N", "anti-aliasing: MSAA samples of the film and droplets (default 4; 1: none)"},
        {"--detail-error", "PX", "fewer quads per patch where that moves the film by at most PX pixels on screen (default 1.5; 0: always --tessellation)"},
    };
}

std::string applyEnvironment(const ParsedArgs& args, const SceneSettings& scene, RenderSettings& settings) {
    std::string image = args.getOr("--environment", scene.environment);
    if (auto background = args.get("--background")) {
        if (*background == "sky") image.clear();
        else if (*background == "environment") {
            if (image.empty()) throw UsageError("--background environment: needs an image (--environment IMAGE or the scene's)");
        } else if (*background == "none") settings.transparent_background = true;
        else throw UsageError("--background: '" + *background + "' is not sky, environment or none");
    }
    if (args.has("--no-ground")) settings.ground = false;
    settings.max_memory_bytes = maxMemoryBytes(args); // the image's own, checked as it is read
    if (args.has("--sun-from-environment")) {
        if (image.empty()) throw UsageError("--sun-from-environment: needs an environment image (--environment IMAGE or the scene's)");
        settings.sun_from_environment = true;
    }
    settings.environment_rotation = float(glm::radians(args.setting("environment_rotation", 0.0)));
    settings.environment_intensity = float(args.setting("environment_intensity", 1.0));
    settings.samples = uint32_t(args.integer("--samples", 4, 1, 64));
    const double detail_error = args.number("--detail-error", settings.detail_error_px);
    if (!(detail_error >= 0.0 && detail_error <= 100.0))
        throw UsageError("--detail-error: " + settingNumber(detail_error) + " is outside 0 to 100 pixels");
    settings.detail_error_px = float(detail_error);
    return image;
}

std::optional<glm::dvec3> pointOption(const ParsedArgs& args, const std::string& flag, const char* range_key) {
    const auto given = args.get(flag);
    if (!given) return std::nullopt;
    return pointText(flag, *given, range_key);
}

glm::dvec3 pointText(const std::string& flag, const std::string& given, const char* range_key) {
    glm::dvec3 point;
    const char* text = given.c_str();
    for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        point[k] = std::strtod(text, &end);
        if (end == text || *end != (k == 2 ? '\0' : ','))
            throw UsageError(flag + ": '" + given + "' is not X,Y,Z (three numbers, world coordinates)");
        if (const std::string problem = settingProblem(settingRange(range_key), point[k]); !problem.empty())
            throw UsageError(flag + ": " + problem);
        text = end + 1;
    }
    return point;
}

FrameSequence frameSequence(const ParsedArgs& args) {
    FrameSequence sequence;
    sequence.frames = int(args.integer("--frames", 1, 1, 1000000));
    sequence.steps_per_frame = args.integer("--steps-per-frame", 1, 0, kMaxStepsPerFrame);
    sequence.prewarm = args.integer("--prewarm", 30, 0, 1000000);
    sequence.first_number = int(args.integer("--first-number", 0, 0, 100000000));
    if (args.has("--fps")) {
        if (args.has("--steps-per-frame")) throw UsageError("--fps: give it or --steps-per-frame, not both");
        sequence.fps = args.setting("fps", 24.0);
    }
    return sequence;
}

void FrameSequence::followFps(double dt) {
    if (!fps) return;
    const double steps = 1.0 / (*fps * dt);
    if (!(steps <= double(kMaxStepsPerFrame)))
        throw UsageError("--fps " + settingNumber(*fps) + " with --dt " + settingNumber(dt) + " s makes " + settingNumber(std::round(steps)) +
                         " steps a frame, over --steps-per-frame's limit of " + std::to_string(kMaxStepsPerFrame) +
                         ": raise --fps or --dt");
    steps_per_frame = std::max(1L, std::lround(steps));
    if (std::abs(double(steps_per_frame) / steps - 1.0) > 0.01)
        std::fprintf(stderr, "bubble: warning: --fps %g with dt %g s: %ld steps a frame make %.4g frames a second\n", *fps, dt,
                     steps_per_frame, 1.0 / (double(steps_per_frame) * dt));
}

double maxMemoryBytes(const ParsedArgs& args) {
    const double limit_gb = args.number("--max-memory-gb", 8.0);
    if (!(limit_gb > 0 && limit_gb < 1e6)) throw UsageError("--max-memory-gb: must be in (0, 1e6)");
    return limit_gb * 1e9;
}

std::vector<OptionSpec> cameraOptions() {
    return {
        {"--camera-position", "X,Y,Z", "the camera's position, world coordinates (default: the scene's camera, or one framing the bubble)"},
        {"--camera-target", "X,Y,Z", "the point it looks at (default: the bubble's centre)"},
        {"--fov", "DEG", "vertical field of view, degrees (default: the scene camera's, or 43)"},
    };
}

ShotCamera::ShotCamera(const SceneSettings& scene, const ParsedArgs& args, const std::vector<glm::vec3>& surface_vertices,
                       const OrbitCamera& still)
    : still_(still) {
    float radius;
    boundingSphere(surface_vertices, centre_, radius);
    const auto position = pointOption(args, "--camera-position", "camera");
    const auto target = pointOption(args, "--camera-target", "camera");
    if (position || target) {
        const glm::vec3 from = position ? glm::vec3(*position) : still_.position();
        const glm::vec3 to = target ? glm::vec3(*target) : centre_;
        if (!(glm::length(to - from) > 1e-6f)) throw UsageError("--camera-target: the camera sits on the point it should look at");
        still_ = cameraLookingFrom(from, glm::normalize(to - from), still_.fov_y, to);
    } else if (scene.camera && scene.camera->animated()) {
        animation_ = scene.camera;
    }
    if (args.has("--fov")) fov_ = float(glm::radians(args.setting("fov", 43.0)));
    if (fov_) still_.fov_y = *fov_;
}

OrbitCamera ShotCamera::at(double seconds) const {
    if (!animation_) return still_;
    const SceneCamera c = animation_->at(seconds);
    OrbitCamera camera = cameraLookingFrom(c.position, c.forward, fov_ ? *fov_ : c.yfov, centre_);
    return camera;
}

} // namespace bubble
