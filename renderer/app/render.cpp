// `bubble render`: frames of the bubble drawn offscreen, read back and written as PNG or EXR.
#include "app/commands.h"
#include "app/output_files.h"
#include "app/scene_setup.h"
#include "base/file_names.h"
#include "base/work_queue.h"
#include "common/colormap.h"
#include "render/image_output.h"
#include "render/legend.h"
#include "scene/setting_ranges.h"
#include "simulation/simulation.h"

#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace bubble {

namespace {

const CommandSpec kRenderSpec{
    "render",
    "[SCENE] [options]",
    "Render frames of the bubble headless (no window, no display needed) into image files.\n"
    "SCENE is a glTF file (default scenes/cube.gltf). PNG frames are tone mapped and sRGB-encoded;\n"
    "EXR frames keep the linear HDR radiance.",
    withOptions(withOptions(withOptions(withOptions(withOptions(frameSequenceOptions(), physicsOptions()), burstOptions()), cameraOptions()),
                            environmentOptions()), {
        {"--size", "WxH", "image size (default 1280x720)"},
        {"--out", "PATTERN", "output file; %04d takes the frame number (default out/frame_%04d.png)"},
        {"--orbit", "DEGREES", "camera turns this much over the sequence (default 0)"},
        {"--exposure", "E", "exposure before the tone map (default 1)"},
        {"--tessellation", "N", "quads per patch side at most (default 16; fewer where --detail-error allows)"},
        {"--debug-view", "NAME", "shaded (default), thickness, velocity, patches or kr"},
        {"--png-bits", "8|16", "PNG bit depth (default 8)"},
        {"--video", "FILE.mp4", "also encode the frames with ffmpeg (PNG frames only)"},
        {"--passes", "LIST", "EXR frames also hold layers: thickness, normal, depth, reflection, transmission (comma-separated)"},
        {"--frame-range", "A:B", "render only frames A to B of the shot (file numbers), from the nearest checkpoint at or before A"},
        {"--save-state-every", "K", "write a checkpoint of the flow every K frames (to --state-pattern)"},
        {"--state-pattern", "PATTERN", "checkpoint files, %d the frame number (say state/shot_%04d.bubblestate)"},
        allowOutsideUrisOption(),
        maxMemoryOption(),
    }),
    1};

uint32_t debugView(const std::string& name) {
    const char* names[] = {"shaded", "thickness", "velocity", "patches", "kr"};
    for (uint32_t k = 0; k < 5; ++k)
        if (name == names[k]) return k;
    throw UsageError("--debug-view: '" + name + "' is not shaded, thickness, velocity, patches or kr");
}

// A compositing pass: its EXR channels and how the renderer draws it.
struct CompositingPass {
    const char* name;
    std::vector<std::string> channels; // the layer's, of the pass's RGB
    uint32_t view;                     // BubblePush's view number
    bool transparent, unit_background, droplets;
};
const CompositingPass kPasses[] = {
    {"thickness", {"thickness.Y"}, gpu::kPassThickness, true, false, false},
    {"normal", {"normal.X", "normal.Y", "normal.Z"}, gpu::kPassNormal, true, false, false},
    {"depth", {"depth.Z"}, gpu::kPassDepth, true, false, false},
    {"reflection", {"reflection.R", "reflection.G", "reflection.B"}, 0, true, false, true},
    {"transmission", {"transmission.R", "transmission.G", "transmission.B"}, gpu::kPassTransmission, false, true, false},
};

std::vector<const CompositingPass*> compositingPasses(const std::string& list) {
    std::vector<const CompositingPass*> out;
    size_t at = 0;
    while (at <= list.size()) {
        const size_t comma = std::min(list.find(',', at), list.size());
        const std::string name = list.substr(at, comma - at);
        const auto pass = std::find_if(std::begin(kPasses), std::end(kPasses), [&](const CompositingPass& p) { return name == p.name; });
        if (pass == std::end(kPasses))
            throw UsageError("--passes: '" + name + "' is not thickness, normal, depth, reflection or transmission");
        if (std::find(out.begin(), out.end(), &*pass) == out.end()) out.push_back(&*pass);
        at = comma + 1;
    }
    return out;
}

// The thickness pass is drawn into half floats, which end at 65504: a thicker film is written
// as that. Says so (true) where any covered pixel holds it.
bool warnThicknessClipped(const std::string& path, const std::vector<float>& rgba) {
    size_t covered = 0, clipped = 0;
    for (size_t p = 0; p + 3 < rgba.size(); p += 4)
        if (rgba[p + 3] > 0) ++covered, clipped += rgba[p] >= 65504.0f;
    if (clipped == 0) return false;
    std::fprintf(stderr, "bubble: warning: %s: the thickness pass holds at most 65504 nm (half floats): %.1f%% of the film's pixels are thicker and read 65504\n",
                 path.c_str(), 100.0 * double(clipped) / double(covered));
    return true;
}

bool haveFfmpeg() { return std::system("command -v ffmpeg >/dev/null 2>&1") == 0; }

} // namespace


int runRender(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kRenderSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kRenderSpec).c_str(), stdout);
        return kExitOk;
    }
    int width = 1280, height = 720;
    if (auto size = args.get("--size")) parseSize("--size", *size, width, height);
    FrameSequence sequence = frameSequence(args);
    const int frames = sequence.frames;
    const std::string pattern = args.getOr("--out", "out/frame_%04d.png");
    const std::string scene = args.positionals().empty() ? std::string(BUBBLE_DEFAULT_SCENE) : args.positionals()[0];
    OutputFiles files;
    files.input("the scene", scene);
    files.input("--environment", args.getOr("--environment", ""));
    files.pattern("--out", pattern, sequence.first_number, frames, {".png", ".exr"});
    ImageWriteOptions write_options;
    write_options.png_bits = int(args.integer("--png-bits", 8, 8, 16));
    if (write_options.png_bits != 8 && write_options.png_bits != 16) throw UsageError("--png-bits: must be 8 or 16");
    const double orbit = args.setting("orbit", 0.0);
    const auto video = args.get("--video");
    const bool exr = lowerExtension(pattern) == ".exr"; // as writeImage decides
    // A farm's share of the shot: frames [range_first, range_last] (indices from 0), resumed
    // from the latest checkpoint at or before the first; checkpoints every save_every frames.
    int range_first = 0, range_last = frames - 1;
    if (auto range = args.get("--frame-range")) {
        int a = 0, b = 0;
        char tail = 0;
        if (std::sscanf(range->c_str(), "%d:%d%c", &a, &b, &tail) != 2 || a > b)
            throw UsageError("--frame-range: '" + *range + "' is not A:B (frame numbers, A <= B)");
        const int last_number = sequence.first_number + frames - 1;
        if (a < sequence.first_number || b > last_number)
            throw UsageError("--frame-range: " + *range + " is outside the shot's frames " + std::to_string(sequence.first_number) + ":" +
                             std::to_string(last_number) + " (--frames, --first-number)");
        range_first = a - sequence.first_number, range_last = b - sequence.first_number;
    }
    const long save_every = args.integer("--save-state-every", 0, 1, 100000000);
    const auto state_pattern = args.get("--state-pattern");
    if (save_every > 0 && !state_pattern) throw UsageError("--save-state-every: needs --state-pattern PATTERN");
    if (state_pattern) files.pattern("--state-pattern", *state_pattern, sequence.first_number, std::max(frames, 2), {});
    if (video && exr) throw UsageError("--video: needs PNG frames, not EXR");
    if (video && args.has("--frame-range")) throw UsageError("--video: encodes a whole shot, not a --frame-range");
    const std::vector<const CompositingPass*> passes = args.has("--passes") ? compositingPasses(*args.get("--passes"))
                                                                            : std::vector<const CompositingPass*>{};
    if (!passes.empty() && !exr) throw UsageError("--passes: needs EXR frames (--out PATTERN.exr)");
    if (video) files.output("--video", *video, {".mp4", ".mov", ".mkv", ".webm"});
    if (video && !haveFfmpeg()) throw std::runtime_error("--video: ffmpeg is not installed (Debian package ffmpeg)");
    SimulationSettings simulation = simulationSettings(args, scene);
    simulation.default_resolution = kSequenceResolution;
    simulation.image_pixels = [&](uint32_t, uint32_t) { return uint64_t(width) * uint64_t(height); };
    simulation.tessellation = uint32_t(args.integer("--tessellation", 16, 1, 128));
    const uint32_t debug_view = debugView(args.getOr("--debug-view", "shaded")); // checked before the scene is read
    Simulation sim(std::move(simulation));
    const SceneSettings& scene_settings = sim.scene();
    if (!args.has("--environment")) files.input("the scene's environment", scene_settings.environment);
    const FluidParams& params = sim.params();
    const BurstParams& burst_params = sim.burstParams();
    sequence.followFps(params.dt);
    RenderSettings settings;
    applySceneLighting(scene_settings, settings);
    settings.exposure = float(args.setting("exposure", scene_settings.exposure));
    settings.tessellation = sim.settings().tessellation;
    settings.debug_view = debug_view;
    settings.whole_hdr = exr; // EXR frames are the HDR image; PNG frames the display one
    const std::string environment = applyEnvironment(args, scene_settings, settings);

    const FluidGrid& grid = sim.grid();
    const nlohmann::json run = sim.runRecord();
    std::printf("bubble: %s model, %u x %u^2 cells, %dx%d\n", filmModelName(params.model), grid.patches, grid.n, width, height);
    vk::Context& context = *sim.context();
    BubbleRenderer& renderer = sim.renderer(settings, environment);
    const vk::OffscreenTarget output(context, uint32_t(width), uint32_t(height), Simulation::kDisplayFormat);
    const ShotCamera shot(scene_settings, args, renderer.vertices(), sim.camera(float(width) / float(height)));

    // The burst: checked after every flow step; once it runs, the flow stands still and each
    // frame moves its clock on by the frame's time over the slowdown.
    int burst_frame = -1;
    // Where the run starts: the latest checkpoint at or before the range's first frame (it holds
    // the flow after that frame's steps), else the shot's start and its prewarm.
    CheckpointInfo info = sim.checkpointInfo();
    info.shot = sequence.timing();
    int start_frame = 0;
    bool resumed = false;
    if (state_pattern && args.has("--frame-range"))
        for (int c = range_first; c >= 0 && !resumed; --c)
            if (const std::string path = framePath(*state_pattern, sequence.first_number + c); std::filesystem::exists(path)) {
                sim.loadState(path, info);
                start_frame = c;
                resumed = true;
                std::printf("bubble: resuming at frame %d from %s\n", sequence.first_number + c, path.c_str());
            }
    if (!resumed)
        for (long s = 0; s < sequence.prewarm && !sim.bursting(); ++s) sim.flowStep();
    const bool progress = isatty(STDERR_FILENO);
    const auto start = std::chrono::steady_clock::now();
    const double frame_seconds = double(sequence.steps_per_frame) * params.dt; // the shot's clock
    const int to_render = range_last - range_first + 1;
    // The thickness and velocity views say what their colours mean.
    std::optional<Legend> legend;
    if (settings.debug_view == 1)
        legend = Legend{"thickness (nm)", "0", settingNumber(settings.thickness_view_nm), [](float t) { return gpu::cubehelix(t); }};
    if (settings.debug_view == 2)
        legend = Legend{"speed (m/s; hue: direction)", "0", settingNumber(settings.speed_view * params.metres_per_unit),
                        [](float t) { return glm::vec3(t); }};
    bool warned_thickness_clipped = false; // once a run
    // Frames are encoded and written on a worker while the next one is simulated and drawn.
    WorkQueue writer(2);
    // Writing checkpoints, the flow runs to the shot's end, drawing only the range.
    const int last_step_frame = save_every > 0 ? frames - 1 : range_last;
    for (int frame = start_frame; frame <= last_step_frame; ++frame) {
        OrbitCamera camera = shot.at(frame * frame_seconds);
        camera.yaw += float(orbit * M_PI / 180.0 * (frames > 1 ? double(frame) / frames : 0.0));
        const long frame_steps = frame == start_frame ? 0 : sequence.steps_per_frame;
        for (long s = 0; s < frame_steps; ++s) {
            if (sim.bursting()) { // the rest of the frame's time, slowed down
                sim.advanceBurst(double(frame_steps - s) * params.dt / burst_params.slowdown);
                break;
            }
            sim.flowStep();
        }
        if (sim.bursting() && burst_frame < 0) burst_frame = frame;
        if (!sim.bursting()) sim.checkFlow(); // no frame of a diverged flow (nor of a resumed one)
        // (not while the film bursts: checkpoints hold no burst, so a resume re-runs it)
        if (save_every > 0 && frame % save_every == 0 && !(resumed && frame == start_frame) && !sim.bursting())
            sim.saveState(framePath(*state_pattern, sequence.first_number + frame), info);
        if (frame < range_first || frame > range_last) continue; // the flow outside the range: no frame
        sim.draw(camera, output);
        const std::string path = framePath(pattern, sequence.first_number + frame);
        auto readHdr = [&] {
            return vk::linearRgba(vk::readbackImage(context, renderer.hdr(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
                                  renderer.hdr().desc().format, size_t(width) * height);
        };
        std::vector<float> rgba = exr ? readHdr() : output.readbackRgba(context);
        if (legend) burnLegend(rgba, width, height, *legend);
        ImageWriteOptions frame_options = write_options;
        frame_options.metadata = frameMetadata(run, sequence.first_number + frame, sim.time());
        auto repair = [](const std::string& file, std::vector<float>& pixels) {
            if (const size_t bad = replaceNonFinite(pixels))
                std::fprintf(stderr, "bubble: warning: %s: %zu non-finite pixel values set to 0\n", file.c_str(), bad);
        };
        if (passes.empty()) {
            writer.push([path, width, height, rgba = std::move(rgba), frame_options, repair]() mutable {
                repair(path, rgba);
                writeImage(path, width, height, rgba, frame_options);
            });
        } else {
            repair(path, rgba);
            // The beauty's RGBA, then each pass drawn again from the same state and camera.
            std::vector<std::string> channels = {"R", "G", "B", "A"};
            std::vector<std::vector<float>> layers;
            const RenderSettings beauty = renderer.settings();
            for (const CompositingPass* pass : passes) {
                RenderSettings& s = renderer.settings();
                s.debug_view = pass->view;
                s.transparent_background = pass->transparent;
                s.unit_background = pass->unit_background;
                sim.draw(camera, output, pass->droplets, false);
                renderer.settings() = beauty;
                layers.push_back(readHdr());
                replaceNonFinite(layers.back());
                if (pass->view == gpu::kPassThickness && !warned_thickness_clipped)
                    warned_thickness_clipped = warnThicknessClipped(path, layers.back());
                channels.insert(channels.end(), pass->channels.begin(), pass->channels.end());
            }
            std::vector<float> pixels;
            pixels.reserve(size_t(width) * height * channels.size());
            for (size_t p = 0; p < size_t(width) * height; ++p) {
                pixels.insert(pixels.end(), rgba.begin() + long(4 * p), rgba.begin() + long(4 * p + 4));
                for (size_t k = 0; k < passes.size(); ++k)
                    for (size_t c = 0; c < passes[k]->channels.size(); ++c) pixels.push_back(layers[k][4 * p + c]);
            }
            writer.push([path, width, height, channels = std::move(channels), pixels = std::move(pixels), frame_options] {
                writeExrChannels(path, width, height, channels, pixels, frame_options.metadata, false);
            });
        }
        requireNoValidationErrors(context);
        if (progress) {
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const int done = frame - range_first + 1;
            const double eta = elapsed / done * (to_render - done);
            const int filled = int(30.0 * done / to_render);
            std::fprintf(stderr, "\r[%s%s] frame %d/%d, ETA %.0f s ", std::string(size_t(filled), '#').c_str(),
                         std::string(size_t(30 - filled), '.').c_str(), done, to_render, eta);
        }
    }
    writer.finish();
    if (progress) std::fprintf(stderr, "\n");
    if (video) {
        const std::string command = "ffmpeg -loglevel error -y -framerate " + settingNumber(sequence.fps.value_or(30.0)) +
                                    " -start_number " + std::to_string(sequence.first_number) + " -i '" + pattern +
                                    "' -c:v libx264 -pix_fmt yuv420p '" + *video + "'";
        if (std::system(command.c_str()) != 0) throw std::runtime_error("--video: ffmpeg failed to encode " + *video);
    }
    if (burst_frame >= 0)
        std::printf("bubble: the film burst at %.4f s (frame %d)%s\n", *sim.burstStart(), burst_frame,
                    sim.gone() ? "; it was gone by the last frame" : "");
    const std::string first_file = framePath(pattern, sequence.first_number + range_first);
    if (to_render == 1) std::printf("wrote 1 frame to %s\n", first_file.c_str());
    else std::printf("wrote %d frames to %s: %s to %s\n", to_render, pattern.c_str(), first_file.c_str(),
                     framePath(pattern, sequence.first_number + range_last).c_str());
    return kExitOk;
}

} // namespace bubble
