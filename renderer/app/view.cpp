// `bubble view`: the interactive viewer in a GLFW window.
#include "app/commands.h"
#include "app/output_files.h"
#include "app/viewer_panel.h"
#include "app/scene_setup.h"
#include "fluid/gpu_solver.h"
#include "render/bubble_renderer.h"
#include "render/image_output.h"
#include "simulation/simulation.h"
#include "vk/check.h"
#include "vk/frames.h"
#include "vk/swapchain.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

namespace bubble {

namespace {

constexpr double kViewerPokeSpeed = 0.3; // m/s inwards: P + click, a finger's gentle push

const CommandSpec kViewSpec{
    "view",
    "[SCENE] [options]",
    "Open the interactive viewer on SCENE (default scenes/cube.gltf).\n"
    "Mouse: left-drag stirs the film where it is grabbed, right-drag orbits, middle-drag pans,\n"
    "the wheel zooms; B + left click bursts the film there; P + left click pokes the shape there\n"
    "(with --shape-dynamics on, at 0.3 m/s). Keys: space pauses, R brings a fresh film back, S\n"
    "saves a screenshot (out/), 1-5 show shaded, thickness, velocity, patches, k_r; H hides the\n"
    "parameter panel; Esc or Q quits. A scene's animation plays as in `simulate`.",
    withOptions(withOptions(withOptions(physicsOptions(), burstOptions()), environmentOptions()), {
        {"--size", "WxH", "initial window size (default 1280x720)"},
        {"--frames", "N", "quit after N frames (scripted runs)"},
        {"--screenshot", "FILE.png", "with --frames: save the last frame there before quitting"},
        {"--screenshot-ui", "", "screenshots show the window as it is, the panel included"},
        {"--resolution", "N", "fluid cells per patch side (default the device profile's: 64 on a GPU, 32 on a CPU device)"},
        {"--exposure", "E", "exposure (default 1)"},
        allowOutsideUrisOption(),
        maxMemoryOption(),
    }),
    1};

struct GlfwSession {
    GlfwSession() {
        glfwSetErrorCallback([](int code, const char* text) { std::fprintf(stderr, "bubble: glfw error %d: %s\n", code, text); });
        if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (is a display reachable?)");
        if (!glfwVulkanSupported()) {
            glfwTerminate();
            throw vk::NoDeviceError("GLFW finds no Vulkan loader; install libvulkan1 and mesa-vulkan-drivers");
        }
    }
    ~GlfwSession() { glfwTerminate(); }
};

struct ViewerInput {
    bool paused = false, resized = false, reset = false, screenshot = false;
    bool burst_armed = false; // B pressed: the next left click bursts the film
    std::optional<glm::dvec2> burst_click; // where that click was (a callback: a click can fall between two frames)
    bool poke_armed = false; // P pressed: the next left click pokes the shape
    std::optional<glm::dvec2> poke_click;
    int debug_view = -1; // a view key pressed this frame
    double scroll = 0;
    ViewerPanel* panel = nullptr;
};

// The film as a frame drew it (`drawn`: the flow's state, or a burst's drawn one as settings
// say) drawn again offscreen, by a renderer of the display image's format, and written as a PNG.
void saveScreenshot(Simulation& sim, const vk::Buffer& drawn, const RenderSettings& settings, const std::string& environment,
                    const OrbitCamera& camera, VkExtent2D extent, const std::string& path) {
    vk::Context& context = *sim.context();
    BubbleRenderer renderer(context, sim.surface().limit, sceneFilmLuts(sim.scene()), Simulation::kDisplayFormat, settings, environment);
    renderer.setFilms(sim.surface().filmFirstPatches());
    vk::OffscreenTarget target(context, extent.width, extent.height);
    context.submitOnce([&](VkCommandBuffer cmd) {
        renderer.record(cmd, drawn, sim.grid().n, camera, target.color().get(), target.color().view(), extent);
        vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    });
    writeImage(path, int(extent.width), int(extent.height), target.readbackRgba(context));
    std::printf("view: saved %s\n", path.c_str());
    std::fflush(stdout);
}

} // namespace

bool displayAvailable() {
    const char* x11 = std::getenv("DISPLAY");
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    return (x11 && *x11) || (wayland && *wayland);
}

int runView(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kViewSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kViewSpec).c_str(), stdout);
        return kExitOk;
    }
    int width = 1280, height = 720;
    if (auto size = args.get("--size")) parseSize("--size", *size, width, height);
    const long max_frames = args.integer("--frames", 0, 1, 100000000); // absent: until the window closes
    const auto screenshot_path = args.get("--screenshot");
    if (screenshot_path && max_frames == 0) throw UsageError("--screenshot needs --frames N");
    const std::string scene = args.positionals().empty() ? std::string(BUBBLE_DEFAULT_SCENE) : args.positionals()[0];
    OutputFiles files;
    files.input("the scene", scene);
    files.input("--environment", args.getOr("--environment", ""));
    if (screenshot_path) files.output("--screenshot", *screenshot_path, {".png", ".exr"});
    SimulationSettings simulation = simulationSettings(args, scene);
    simulation.image_pixels = [&](uint32_t, uint32_t) { return uint64_t(width) * uint64_t(height); };
    simulation.tessellation = RenderSettings{}.tessellation;

    GlfwSession glfw;
    // The device draws into the window: its surface's extensions, and the swapchain.
    vk::ContextOptions& options = simulation.device;
    options.present = true;
    uint32_t extension_count = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extension_count);
    if (!extensions) throw vk::NoDeviceError("GLFW reports no Vulkan surface support on this display");
    for (uint32_t i = 0; i < extension_count; ++i) options.instance_extensions.emplace_back(extensions[i]);
    const auto device = std::make_shared<vk::Context>(options);
    simulation.default_resolution = device->profile().viewer_resolution;
    Simulation sim(std::move(simulation), device);
    vk::Context& context = *device;
    const SceneSettings& scene_settings = sim.scene();
    if (!args.has("--environment")) files.input("the scene's environment", scene_settings.environment);
    const FluidGrid& grid = sim.grid();
    // What the panel edits, applied with setPhysics; its sliders show what the model makes of the defaults.
    FluidParams params = sim.params();
    BurstParams burst_params = sim.burstParams();
    params.viscosity = modelViscosity(params);
    params.gravity = modelGravity(params);
    params.air_friction = airFriction(params, grid.extent * params.metres_per_unit);
    sim.setPhysics(params, burst_params);
    std::printf("bubble: %s model, %u x %u^2 cells\n", filmModelName(params.model), grid.patches, grid.n);

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    std::unique_ptr<GLFWwindow, void (*)(GLFWwindow*)> window(
        glfwCreateWindow(width, height, "bubble", nullptr, nullptr), glfwDestroyWindow);
    if (!window) throw std::runtime_error("cannot create the viewer window");
    ViewerInput input;
    glfwSetWindowUserPointer(window.get(), &input);
    glfwSetFramebufferSizeCallback(window.get(), [](GLFWwindow* w, int, int) {
        static_cast<ViewerInput*>(glfwGetWindowUserPointer(w))->resized = true;
    });
    // Installed before the panel's, which chains to them; the panel keeps what it uses.
    glfwSetScrollCallback(window.get(), [](GLFWwindow* w, double, double dy) {
        auto* in = static_cast<ViewerInput*>(glfwGetWindowUserPointer(w));
        if (!(in->panel && in->panel->wantsMouse())) in->scroll += dy;
    });
    glfwSetMouseButtonCallback(window.get(), [](GLFWwindow* w, int button, int action, int) {
        auto* in = static_cast<ViewerInput*>(glfwGetWindowUserPointer(w));
        if (button != GLFW_MOUSE_BUTTON_LEFT || action != GLFW_PRESS || !(in->burst_armed || in->poke_armed) ||
            (in->panel && in->panel->wantsMouse()))
            return;
        double x, y;
        glfwGetCursorPos(w, &x, &y);
        (in->burst_armed ? in->burst_click : in->poke_click) = glm::dvec2(x, y);
        in->burst_armed = in->poke_armed = false;
    });
    glfwSetKeyCallback(window.get(), [](GLFWwindow* w, int key, int, int action, int) {
        auto* in = static_cast<ViewerInput*>(glfwGetWindowUserPointer(w));
        if (action != GLFW_PRESS || (in->panel && in->panel->wantsKeyboard())) return;
        if (key == GLFW_KEY_SPACE) in->paused = !in->paused;
        if (key == GLFW_KEY_R) in->reset = true;
        if (key == GLFW_KEY_B) in->burst_armed = true, in->poke_armed = false;
        if (key == GLFW_KEY_P) in->poke_armed = true, in->burst_armed = false;
        if (key == GLFW_KEY_S) in->screenshot = true;
        if (key == GLFW_KEY_H && in->panel) in->panel->visible = !in->panel->visible;
        if (key >= GLFW_KEY_1 && key <= GLFW_KEY_5) in->debug_view = key - GLFW_KEY_1;
        if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) glfwSetWindowShouldClose(w, GLFW_TRUE);
    });

    VkSurfaceKHR surface_khr;
    VK_CHECK(glfwCreateWindowSurface(context.instance(), window.get(), nullptr, &surface_khr));
    auto framebufferExtent = [&] {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window.get(), &w, &h);
        return VkExtent2D{uint32_t(w), uint32_t(h)};
    };
    vk::Swapchain swapchain(context, surface_khr, framebufferExtent());
    RenderSettings settings;
    applySceneLighting(scene_settings, settings);
    settings.exposure = float(args.setting("exposure", scene_settings.exposure));
    settings.whole_hdr = false; // only the display image is shown
    const std::string environment = applyEnvironment(args, scene_settings, settings);
    BubbleRenderer& renderer = sim.renderer(swapchain.format(), settings, environment);
    OrbitCamera camera = sceneCamera(scene_settings, sim.framed(renderer.vertices()));
    glm::vec3 centre;
    float radius; // sizes the stirring splat
    boundingSphere(renderer.vertices(), centre, radius);
    ViewerPanel panel(context, window.get(), swapchain);
    input.panel = &panel;
    vk::FrameRing frames(context, 2);
    std::vector<vk::Semaphore> acquired;
    // The state each frame in flight draws, its own copy: the next frame's steps run while
    // this one is drawn and never write what it reads.
    std::vector<vk::Buffer> drawn_state;
    for (uint32_t i = 0; i < frames.framesInFlight(); ++i)
        drawn_state.emplace_back(context, sim.drawnBytes(), Simulation::kDrawnUsage, vk::MemoryUse::GpuOnly);
    const vk::Buffer* last_drawn = nullptr;
    bool stepped = false; // the frame before recorded a flow step
    // --screenshot-ui: what the window shows, copied from the swapchain image of the frame.
    const bool screenshot_ui = args.has("--screenshot-ui");
    if (screenshot_ui && !swapchain.readable()) throw std::runtime_error("--screenshot-ui: this display's swapchain cannot be read back");
    vk::Buffer window_pixels;
    for (uint32_t i = 0; i < frames.framesInFlight(); ++i) {
        VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore sem;
        VK_CHECK(vkCreateSemaphore(context.device(), &info, nullptr, &sem));
        acquired.emplace_back(context.device(), sem);
    }

    using Clock = std::chrono::steady_clock;
    auto last = Clock::now();
    double frame_ms = 0, last_x = 0, last_y = 0;
    glfwGetCursorPos(window.get(), &last_x, &last_y);
    long presented = 0;
    int screenshots = 0;
    bool needs_recreate = false;
    // What a resize replaces (the swapchain, the panel's framebuffers, the renderer's target) is
    // destroyed once the frames that used it are done.
    const vk::Swapchain::Retire retire = [&frames](std::function<void()> destroy) { frames.retire(std::move(destroy)); };
    renderer.setRetire(retire);
    while (!glfwWindowShouldClose(window.get()) && (max_frames == 0 || presented < max_frames)) {
        glfwPollEvents();
        if (input.resized || needs_recreate) {
            const VkExtent2D extent = framebufferExtent();
            if (extent.width == 0 || extent.height == 0) {
                glfwWaitEvents(); // minimised: nothing to draw into
                continue;
            }
            swapchain.recreate(extent, retire);
            input.resized = needs_recreate = false;
        }
        // Mouse: orbit, pan, zoom, stir.
        double mx, my;
        glfwGetCursorPos(window.get(), &mx, &my);
        const float dx = float(mx - last_x), dy = float(my - last_y);
        last_x = mx, last_y = my;
        const VkExtent2D extent = swapchain.extent();
        const float aspect = float(extent.width) / float(extent.height);
        StepInput step_input;
        const bool mouse_free = !panel.wantsMouse();
        if (mouse_free && glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS) {
            camera.yaw += dx * 0.008f;
            camera.pitch = std::clamp(camera.pitch + dy * 0.008f, -1.5f, 1.5f);
        }
        if (mouse_free && glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS) {
            const glm::mat4 v = camera.view();
            const glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
            camera.target += (-dx * right + dy * up) * (camera.distance * 0.0015f);
        }
        if (input.scroll != 0) {
            camera.distance *= std::pow(0.9f, float(input.scroll));
            input.scroll = 0;
        }
        // The film's point under window position (x, y) in pixels, if the ray there meets it.
        auto filmAt = [&](double x, double y) {
            glm::vec3 origin, direction;
            camera.ray(float(x) / extent.width, float(y) / extent.height, aspect, origin, direction);
            return sim.filmAt(origin, direction);
        };
        std::optional<glm::vec3> poke;
        if (input.burst_click) {
            if (const auto hit = filmAt(input.burst_click->x, input.burst_click->y)) poke = hit->point;
            input.burst_click.reset();
        } else if (input.poke_click) {
            if (const auto hit = filmAt(input.poke_click->x, input.poke_click->y)) {
                try {
                    sim.pokeShape(glm::dvec3(hit->point), kViewerPokeSpeed);
                } catch (const InputError& e) {
                    std::printf("view: P then a click pokes the shape; %s (start with --shape-dynamics on)\n", e.what());
                    std::fflush(stdout);
                }
            }
            input.poke_click.reset();
        } else if (input.burst_armed || input.poke_armed) {
            // No stirring while a burst or a poke is armed.
        } else if (mouse_free && glfwGetMouseButton(window.get(), GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS && (dx != 0 || dy != 0)) {
            if (const auto grabbed = filmAt(mx, my)) {
                const glm::mat4 v = camera.view();
                const glm::vec3 right(v[0][0], v[1][0], v[2][0]), up(v[0][1], v[1][1], v[2][1]);
                const glm::vec3 drag = (dx * right - dy * up) * (40.0f * radius / float(extent.height));
                // It stirs the film under the pointer alone, not a neighbour within its reach.
                step_input.splats.push_back({grabbed->point, 0.18f * radius, drag / std::max(float(params.dt), 1e-3f), grabbed->film});
            }
        }
        if (input.debug_view >= 0) renderer.settings().debug_view = uint32_t(input.debug_view);
        input.debug_view = -1;
        const bool burst_began = sim.burstStart().has_value();
        const PanelStatus status{frame_ms, sim.time(), grid.n, grid.patches, burst_began, 1e3 * sim.burstClock()};
        const PanelRequests requests = panel.build(params, burst_params, renderer.settings(), input.paused, status);
        const bool fresh = input.reset || requests.reset;
        if (fresh) frames.waitAll(); // another model: its operator is uploaded
        // (the thickness range, which the panel edits too, applies on reset)
        if (requests.flow_changed || fresh) sim.setPhysics(params, burst_params);
        if (requests.save_settings) {
            const std::string out = savedScenePath(scene);
            try {
                saveSceneWithSettings(scene, out, {params, burst_params, renderer.settings().exposure});
                std::printf("view: saved the settings to %s\n", out.c_str());
            } catch (const std::exception& e) {
                std::fprintf(stderr, "bubble: error: %s\n", e.what()); // the viewer goes on
            }
            std::fflush(stdout);
        }
        if (requests.burst_here) {
            // Where the view's axis meets the film, else the film nearest the camera.
            const auto hit = filmAt(0.5 * extent.width, 0.5 * extent.height);
            poke = hit ? hit->point : camera.position();
        }
        if (fresh) {
            sim.reset(); // a fresh bubble
            input.reset = false;
        }
        // Every 30 frames the flow's figures against its bounds (flow_bounds.h): a diverged flow
        // is stopped, reset to its start and paused with a message, not drawn.
        if (!input.paused && !sim.bursting() && presented % 30 == 29) {
            frames.waitAll();
            if (const std::string problem = sim.flowProblem(); !problem.empty()) {
                std::fprintf(stderr, "bubble: error: the flow diverged by %.2f s: %s; it is reset to its start and paused\n",
                             sim.time(), problem.c_str());
                sim.reset();
                input.paused = true;
            }
        }
        if (const auto due = sim.scheduledBurst(); due && !poke) poke = glm::vec3(*due);
        if (poke) {
            frames.waitAll(); // the seed pass reads the film the frames in flight are done with
            sim.burstAt(glm::dvec3(*poke));
            std::printf("view: the film bursts at (%.3f, %.3f, %.3f), %.2f s\n", poke->x, poke->y, poke->z, sim.time());
            std::fflush(stdout);
        }
        if (sim.ruptureFound()) std::printf("view: the film ruptured at %.2f s\n", sim.time()), std::fflush(stdout);

        if (stepped && sim.surfaceMoves()) { // the surface moves on with the last frame's step, once it is done
            frames.waitAll();
            sim.moveSurfaceOn(1);
        }
        stepped = false;
        VkCommandBuffer cmd = frames.begin();
        VkSemaphore acquire_sem = acquired[frames.slot()];
        uint32_t image = 0;
        if (swapchain.acquire(acquire_sem, image) == vk::Swapchain::Status::OutOfDate) {
            frames.submit(); // keep the ring's fence cycle; nothing was drawn
            needs_recreate = true;
            continue;
        }
        const vk::Buffer& state = drawn_state[frames.slot()];
        if (!input.paused) {
            // The flow stands still while the film bursts: a frame's time of the burst, slowed down.
            if (sim.bursting()) sim.recordBurst(cmd, params.dt / burst_params.slowdown);
            else {
                sim.recordStep(cmd, step_input, GpuFluidSolver::kInteractiveCycles);
                stepped = true;
            }
        }
        sim.recordDrawn(cmd, state);
        sim.recordDraw(cmd, state, camera, swapchain.image(image), swapchain.view(image), extent);
        last_drawn = &state;
        panel.record(cmd, swapchain, image, retire);
        const bool capture = screenshot_ui && (input.screenshot || (screenshot_path && presented + 1 == max_frames));
        if (capture) {
            window_pixels = vk::Buffer(context, VkDeviceSize(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                       vk::MemoryUse::Readback);
            vk::transition(cmd, swapchain.image(image), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                           VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
            VkBufferImageCopy region{};
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {extent.width, extent.height, 1};
            vkCmdCopyImageToBuffer(cmd, swapchain.image(image), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, window_pixels, 1, &region);
            vk::transition(cmd, swapchain.image(image), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                           VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        }
        vk::transition(cmd, swapchain.image(image), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                       VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
        frames.submit(acquire_sem, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, swapchain.renderFinished(image));
        if (swapchain.present(image) == vk::Swapchain::Status::OutOfDate) needs_recreate = true;
        ++presented;
        requireNoValidationErrors(context);

        const auto now = Clock::now();
        frame_ms = 0.9 * frame_ms + 0.1 * std::chrono::duration<double, std::milli>(now - last).count();
        last = now;
        if (presented % 10 == 0) {
            char title[160];
            std::snprintf(title, sizeof title, "bubble - %s - %.1f ms/frame - sim %.2f s%s%s", scene.c_str(), frame_ms,
                          sim.time(), sim.burstStart() ? " - bursting" : "", input.paused ? " (paused)" : "");
            glfwSetWindowTitle(window.get(), title);
        }
        if (presented == 10) {
            std::printf("view: presented %ld frames at %ux%u\n", presented, extent.width, extent.height);
            std::fflush(stdout);
        }
        if (input.screenshot || (screenshot_path && presented == max_frames)) {
            frames.waitAll();
            const std::string path = screenshot_path && presented == max_frames
                                         ? *screenshot_path
                                         : "out/screenshot_" + std::to_string(screenshots++) + ".png";
            if (screenshot_ui) {
                // The swapchain's 8-bit values are what the display shows, sRGB-encoded (a UNORM
                // swapchain's too): decoded as the sRGB format of the same layout, opaque.
                const auto* mapped = static_cast<const unsigned char*>(window_pixels.mapped());
                const std::vector<unsigned char> bytes(mapped, mapped + window_pixels.size());
                const VkFormat f = swapchain.format();
                const bool bgra = f == VK_FORMAT_B8G8R8A8_SRGB || f == VK_FORMAT_B8G8R8A8_UNORM;
                std::vector<float> rgba = vk::linearRgba(bytes, bgra ? VK_FORMAT_B8G8R8A8_SRGB : VK_FORMAT_R8G8B8A8_SRGB,
                                                         size_t(extent.width) * extent.height);
                for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 1.0f;
                writeImage(path, int(extent.width), int(extent.height), rgba);
                std::printf("view: saved %s\n", path.c_str());
                std::fflush(stdout);
            } else {
                saveScreenshot(sim, last_drawn ? *last_drawn : sim.gpuSolver()->currentState(), renderer.settings(), environment, camera,
                               extent, path);
            }
            input.screenshot = false;
        }
    }
    frames.waitAll();
    std::printf("view: presented %ld frames\n", presented);
    return kExitOk;
}

} // namespace bubble
