#pragma once
// The viewer's parameter panel (Dear ImGui): flow, film and light settings, read back each
// frame. Drawn over the swapchain image after the bubble pass, in a render pass of its own
// (Debian's ImGui 1.86 Vulkan backend predates dynamic rendering).
#include "burst/burst_params.h"
#include "fluid/fluid_params.h"
#include "render/bubble_renderer.h"
#include "vk/handle.h"
#include "vk/swapchain.h"

#include <vector>

struct GLFWwindow;

namespace bubble {

namespace vk {
class Context;
} // namespace vk

// What the panel shows besides the settings it edits.
struct PanelStatus {
    double frame_ms = 0;
    double sim_time = 0;
    uint32_t resolution = 0;
    uint32_t patches = 0;
    bool bursting = false;   // the film is bursting (or gone)
    double burst_ms = 0;     // how far, in its own time
};

// What the user asked for this frame.
struct PanelRequests {
    bool reset = false;         // restart the flow (new thickness range)
    bool flow_changed = false;  // FluidParams edited
    bool burst_here = false;    // poke the film where the view's centre meets it
    bool save_settings = false; // write the settings into a copy of the scene (extras.bubble)
};

class ViewerPanel {
public:
    // Installs ImGui's GLFW callbacks, which chain to those already set on `window`.
    ViewerPanel(vk::Context& context, GLFWwindow* window, const vk::Swapchain& swapchain);
    ~ViewerPanel();
    ViewerPanel(const ViewerPanel&) = delete;
    ViewerPanel& operator=(const ViewerPanel&) = delete;

    bool visible = true;
    // True while the pointer or the keyboard belongs to the panel (no orbit, no stirring).
    bool wantsMouse() const;
    bool wantsKeyboard() const;

    // Builds this frame's panel from the current settings; edits go straight into them.
    PanelRequests build(FluidParams& params, BurstParams& burst, RenderSettings& settings, bool& paused, const PanelStatus& status);
    // Draws it over swapchain image `image` (COLOR_ATTACHMENT_OPTIMAL before and after); the
    // framebuffers of an older swapchain go through `retire`.
    void record(VkCommandBuffer cmd, const vk::Swapchain& swapchain, uint32_t image, const vk::Swapchain::Retire& retire);

private:
    void rebuildFramebuffers(const vk::Swapchain& swapchain, const vk::Swapchain::Retire& retire = {});

    vk::Context& context_;
    vk::DescriptorPool pool_;
    vk::RenderPass render_pass_;
    std::vector<vk::Framebuffer> framebuffers_;
    uint64_t swapchain_generation_ = ~0ull;
    bool frame_built_ = false;
};

} // namespace bubble
