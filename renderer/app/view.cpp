// `bubble view`: the interactive viewer in a GLFW window.
#include "app/commands.h"
#include "render/test_card.h"
#include "vk/check.h"
#include "vk/frames.h"
#include "vk/image.h"
#include "vk/swapchain.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace bubble {

namespace {

const CommandSpec kViewSpec{
    "view",
    "[options]",
    "Open the interactive viewer. Until the bubble pass lands it shows the foundation's test card.\n"
    "Keys: space pauses, Esc or Q quits.",
    {
        {"--size", "WxH", "initial window size (default 1280x720)"},
        {"--frames", "N", "quit after N frames (for scripted runs)"},
    },
    0};

struct GlfwSession {
    GlfwSession() {
        glfwSetErrorCallback([](int code, const char* text) {
            std::fprintf(stderr, "bubble: glfw error %d: %s\n", code, text);
        });
        if (!glfwInit()) throw std::runtime_error("cannot initialise GLFW (is a display reachable?)");
        if (!glfwVulkanSupported()) {
            glfwTerminate();
            throw vk::NoDeviceError("GLFW finds no Vulkan loader; install libvulkan1 and mesa-vulkan-drivers");
        }
    }
    ~GlfwSession() { glfwTerminate(); }
};

struct ViewerState {
    bool paused = false;
    bool resized = false;
};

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
    const long max_frames = args.integer("--frames", 0, 0, 100000000);

    GlfwSession glfw;
    vk::ContextOptions options = contextOptions(args);
    options.present = true;
    uint32_t extension_count = 0;
    const char** extensions = glfwGetRequiredInstanceExtensions(&extension_count);
    if (!extensions) throw vk::NoDeviceError("GLFW reports no Vulkan surface support on this display");
    for (uint32_t i = 0; i < extension_count; ++i) options.instance_extensions.emplace_back(extensions[i]);
    vk::Context context(options);

    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    std::unique_ptr<GLFWwindow, void (*)(GLFWwindow*)> window(
        glfwCreateWindow(width, height, "bubble", nullptr, nullptr), glfwDestroyWindow);
    if (!window) throw std::runtime_error("cannot create the viewer window");
    ViewerState state;
    glfwSetWindowUserPointer(window.get(), &state);
    glfwSetFramebufferSizeCallback(window.get(), [](GLFWwindow* w, int, int) {
        static_cast<ViewerState*>(glfwGetWindowUserPointer(w))->resized = true;
    });
    glfwSetKeyCallback(window.get(), [](GLFWwindow* w, int key, int, int action, int) {
        if (action != GLFW_PRESS) return;
        auto* s = static_cast<ViewerState*>(glfwGetWindowUserPointer(w));
        if (key == GLFW_KEY_SPACE) s->paused = !s->paused;
        if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) glfwSetWindowShouldClose(w, GLFW_TRUE);
    });

    VkSurfaceKHR surface;
    VK_CHECK(glfwCreateWindowSurface(context.instance(), window.get(), nullptr, &surface));
    auto framebufferExtent = [&] {
        int w = 0, h = 0;
        glfwGetFramebufferSize(window.get(), &w, &h);
        return VkExtent2D{uint32_t(w), uint32_t(h)};
    };
    vk::Swapchain swapchain(context, surface, framebufferExtent());
    TestCard card(context, swapchain.format(), VK_FORMAT_UNDEFINED);
    vk::FrameRing frames(context, 2);
    std::vector<vk::Semaphore> acquired;
    for (uint32_t i = 0; i < frames.framesInFlight(); ++i) {
        VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore sem;
        VK_CHECK(vkCreateSemaphore(context.device(), &info, nullptr, &sem));
        acquired.emplace_back(context.device(), sem);
    }

    using Clock = std::chrono::steady_clock;
    auto last = Clock::now();
    float angle = 0.0f;
    long presented = 0;
    bool needs_recreate = false;
    while (!glfwWindowShouldClose(window.get()) && (max_frames == 0 || presented < max_frames)) {
        glfwPollEvents();
        if (state.resized || needs_recreate) {
            const VkExtent2D extent = framebufferExtent();
            if (extent.width == 0 || extent.height == 0) {
                glfwWaitEvents(); // minimised: nothing to draw into
                continue;
            }
            swapchain.recreate(extent);
            state.resized = needs_recreate = false;
        }
        const auto now = Clock::now();
        const float dt = std::chrono::duration<float>(now - last).count();
        last = now;
        if (!state.paused) angle += dt * 0.8f;

        VkCommandBuffer cmd = frames.begin();
        VkSemaphore acquire_sem = acquired[frames.slot()];
        uint32_t image = 0;
        if (swapchain.acquire(acquire_sem, image) == vk::Swapchain::Status::OutOfDate) {
            frames.submit(); // keep the ring's fence cycle; nothing was drawn
            needs_recreate = true;
            continue;
        }
        const VkExtent2D extent = swapchain.extent();
        vk::transition(cmd, swapchain.image(image), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                       VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
        VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        color.imageView = swapchain.view(image);
        color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        VkRenderingInfo rendering{VK_STRUCTURE_TYPE_RENDERING_INFO};
        rendering.renderArea = {{0, 0}, extent};
        rendering.layerCount = 1;
        rendering.colorAttachmentCount = 1;
        rendering.pColorAttachments = &color;
        vkCmdBeginRendering(cmd, &rendering);
        VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0, 1};
        VkRect2D scissor{{0, 0}, extent};
        vkCmdSetViewport(cmd, 0, 1, &viewport);
        vkCmdSetScissor(cmd, 0, 1, &scissor);
        card.draw(cmd, angle, float(extent.width) / float(extent.height));
        vkCmdEndRendering(cmd);
        vk::transition(cmd, swapchain.image(image), VK_IMAGE_ASPECT_COLOR_BIT,
                       VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
        frames.submit(acquire_sem, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                      swapchain.renderFinished(image));
        if (swapchain.present(image) == vk::Swapchain::Status::OutOfDate) needs_recreate = true;
        ++presented;
        if (presented == 10) {
            std::printf("view: presented %ld frames at %ux%u\n", presented, extent.width, extent.height);
            std::fflush(stdout);
        }
        requireNoValidationErrors(context);
    }
    frames.waitAll();
    std::printf("view: presented %ld frames\n", presented);
    return kExitOk;
}

} // namespace bubble
