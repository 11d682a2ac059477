#include "app/viewer_panel.h"

#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"
#include "vk/swapchain.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace bubble {

namespace {

void checkImGuiResult(VkResult result) {
    if (result != VK_SUCCESS) throw std::runtime_error("Dear ImGui's Vulkan backend: VkResult " + std::to_string(int(result)));
}

// The panel's colour attachment: what the bubble pass left, loaded and kept.
vk::RenderPass makeOverlayPass(VkDevice device, VkFormat format) {
    VkAttachmentDescription color{};
    color.format = format;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    VkAttachmentReference reference{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &reference;
    // After the bubble pass's writes to the same image.
    VkSubpassDependency dependency{};
    dependency.srcSubpass = VK_SUBPASS_EXTERNAL;
    dependency.dstSubpass = 0;
    dependency.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependency.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependency.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dependency.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
    info.attachmentCount = 1;
    info.pAttachments = &color;
    info.subpassCount = 1;
    info.pSubpasses = &subpass;
    info.dependencyCount = 1;
    info.pDependencies = &dependency;
    VkRenderPass pass;
    VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &pass));
    return vk::RenderPass(device, pass);
}

// A slider over several decades (viscosity, drainage), in the value's own units.
bool logSlider(const char* label, double& value, float low, float high, const char* format) {
    float v = float(value);
    const bool changed = ImGui::SliderFloat(label, &v, low, high, format, ImGuiSliderFlags_Logarithmic);
    if (changed) value = v;
    return changed;
}

bool slider(const char* label, double& value, float low, float high, const char* format) {
    float v = float(value);
    const bool changed = ImGui::SliderFloat(label, &v, low, high, format);
    if (changed) value = v;
    return changed;
}

} // namespace

ViewerPanel::ViewerPanel(vk::Context& context, GLFWwindow* window, const vk::Swapchain& swapchain) : context_(context) {
    const VkDevice device = context.device();
    pool_ = vk::makeDescriptorPool(device, 8, {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8}},
                                   VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT);
    render_pass_ = makeOverlayPass(device, swapchain.format());

    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini beside the user's files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, true);
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = context.instance();
    info.PhysicalDevice = context.physicalDevice();
    info.Device = device;
    info.QueueFamily = context.queueFamily();
    info.Queue = context.queue();
    info.DescriptorPool = pool_;
    info.MinImageCount = 2;
    info.ImageCount = std::max(2u, swapchain.imageCount());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkImGuiResult;
    ImGui_ImplVulkan_Init(&info, render_pass_);
    context.submitOnce([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
    rebuildFramebuffers(swapchain);
}

ViewerPanel::~ViewerPanel() {
    vkDeviceWaitIdle(context_.device());
    ImGui_ImplVulkan_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

bool ViewerPanel::wantsMouse() const { return visible && ImGui::GetIO().WantCaptureMouse; }
bool ViewerPanel::wantsKeyboard() const { return visible && ImGui::GetIO().WantCaptureKeyboard; }

void ViewerPanel::rebuildFramebuffers(const vk::Swapchain& swapchain, const vk::Swapchain::Retire& retire) {
    if (retire) {
        auto old = std::make_shared<std::vector<vk::Framebuffer>>(std::move(framebuffers_));
        retire([old]() mutable { old.reset(); });
    }
    framebuffers_.clear();
    const VkExtent2D extent = swapchain.extent();
    for (uint32_t i = 0; i < swapchain.imageCount(); ++i) {
        VkImageView view = swapchain.view(i);
        VkFramebufferCreateInfo info{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
        info.renderPass = render_pass_;
        info.attachmentCount = 1;
        info.pAttachments = &view;
        info.width = extent.width;
        info.height = extent.height;
        info.layers = 1;
        VkFramebuffer framebuffer;
        VK_CHECK(vkCreateFramebuffer(context_.device(), &info, nullptr, &framebuffer));
        framebuffers_.emplace_back(context_.device(), framebuffer);
    }
    swapchain_generation_ = swapchain.generation();
}

PanelRequests ViewerPanel::build(FluidParams& params, BurstParams& burst, RenderSettings& settings, bool& paused,
                                 const PanelStatus& status) {
    PanelRequests requests;
    frame_built_ = visible;
    if (!visible) return requests;
    ImGui_ImplVulkan_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    const ImGuiViewport* viewport = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(viewport->WorkPos.x + viewport->WorkSize.x - 8, viewport->WorkPos.y + 8),
                            ImGuiCond_Always, ImVec2(1, 0));
    ImGui::SetNextWindowSize(ImVec2(290, 0), ImGuiCond_Always);
    ImGui::Begin("bubble (H hides)", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
    ImGui::PushItemWidth(-90.0f); // room for the labels
    ImGui::Text("%.1f ms/frame (%.1f fps)", status.frame_ms, status.frame_ms > 0 ? 1000.0 / status.frame_ms : 0.0);
    ImGui::Text("sim %.2f s, %u patches x %u^2", status.sim_time, status.patches, status.resolution);
    ImGui::Checkbox("paused (space)", &paused);
    ImGui::SameLine();
    requests.reset = ImGui::Button("reset flow (R)");
    requests.save_settings = ImGui::Button("save settings (into NAME.saved.gltf)");

    if (ImGui::CollapsingHeader("flow", ImGuiTreeNodeFlags_DefaultOpen)) {
        bool changed = false;
        int model = params.model == FilmModel::Stam ? 1 : 0;
        const char* models[] = {"chemomechanical", "stam"};
        if (ImGui::Combo("model", &model, models, IM_ARRAYSIZE(models))) {
            // Another model starts afresh, with its own defaults for what it reads differently.
            params.model = model == 1 ? FilmModel::Stam : FilmModel::Chemomechanical;
            params.viscosity = -1;
            params.gravity = -1;
            params.viscosity = modelViscosity(params);
            params.gravity = modelGravity(params);
            requests.reset = true;
            changed = true;
        }
        if (params.model == FilmModel::Stam) {
            changed |= logSlider("viscosity", params.viscosity, 1e-9f, 1e-2f, "%.1e m2/s");
            changed |= slider("gravity", params.gravity, 0.0f, 0.5f, "%.3f m/s2");
            changed |= slider("buoyancy", params.buoyancy, 0.0f, 2.0f, "%.2f");
            changed |= logSlider("drainage", params.drainage, 1e-4f, 0.5f, "%.4f");
        } else {
            changed |= logSlider("surfactant", params.surfactant, 1e-8f, 1e-4f, "%.1e mol/m2");
            changed |= slider("air flow", params.air_flow, 0.0f, 0.3f, "%.3f m/s");
            changed |= logSlider("air scale", params.air_scale, 0.003f, 0.3f, "%.3f m");
            changed |= logSlider("air friction", params.air_friction, 1e-3f, 1.0f, "%.3f kg/m2s");
            changed |= logSlider("viscosity", params.viscosity, 1e-7f, 1e-2f, "%.1e m2/s");
            changed |= slider("gravity", params.gravity, 0.0f, 20.0f, "%.2f m/s2");
            changed |= slider("temperature", params.temperature, 273.15f, 373.15f, "%.1f K");
            changed |= slider("rupture", params.rupture_nm, 0.0f, 100.0f, "%.0f nm");
        }
        changed |= slider("evaporation", params.evaporation, 0.0f, 50.0f, "%.1f nm/s");
        changed |= logSlider("metres/unit", params.metres_per_unit, 1e-3f, 1.0f, "%.3f m");
        changed |= logSlider("time step", params.dt, 1e-3f, 0.1f, "%.4f s");
        requests.flow_changed = changed;
        float range[2] = {float(params.thickness_min_nm), float(params.thickness_max_nm)};
        if (ImGui::DragFloat2("thickness", range, 5.0f, 0.0f, 3000.0f, "%.0f nm")) {
            params.thickness_min_nm = std::min(range[0], range[1]);
            params.thickness_max_nm = std::max(range[0], range[1]);
        }
        ImGui::TextDisabled("the thickness range applies on reset");
    }
    if (ImGui::CollapsingHeader("burst", ImGuiTreeNodeFlags_DefaultOpen)) {
        requests.burst_here = ImGui::Button("burst here");
        ImGui::SameLine();
        if (status.bursting) ImGui::Text("bursting: %.2f ms", status.burst_ms);
        else ImGui::TextDisabled("B + click: burst there");
        logSlider("slowdown", burst.slowdown, 1.0f, 1e4f, "%.0f x");
    }
    if (ImGui::CollapsingHeader("image", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderFloat("exposure", &settings.exposure, 0.05f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
        // The sun as azimuth and elevation, degrees.
        const glm::vec3 d = glm::normalize(settings.sun_direction);
        float azimuth = glm::degrees(std::atan2(d.x, d.z)), elevation = glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f)));
        const bool turned = ImGui::SliderFloat("sun azimuth", &azimuth, -180.0f, 180.0f, "%.0f deg") |
                            ImGui::SliderFloat("sun height", &elevation, -10.0f, 90.0f, "%.0f deg");
        if (turned) {
            const float a = glm::radians(azimuth), e = glm::radians(elevation);
            settings.sun_direction = glm::vec3(std::cos(e) * std::sin(a), std::sin(e), std::cos(e) * std::cos(a));
        }
        ImGui::SliderFloat("sun", &settings.sun_radiance, 0.0f, 10.0f, "radiance %.2f");
        const char* views[] = {"shaded", "thickness", "velocity", "patches", "k_r"};
        int view = int(settings.debug_view);
        if (ImGui::Combo("view (1-5)", &view, views, IM_ARRAYSIZE(views))) settings.debug_view = uint32_t(view);
    }
    ImGui::PopItemWidth();
    ImGui::End();
    ImGui::Render();
    return requests;
}

void ViewerPanel::record(VkCommandBuffer cmd, const vk::Swapchain& swapchain, uint32_t image,
                         const vk::Swapchain::Retire& retire) {
    if (!frame_built_) return;
    if (swapchain.generation() != swapchain_generation_) rebuildFramebuffers(swapchain, retire);
    VkRenderPassBeginInfo begin{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
    begin.renderPass = render_pass_;
    begin.framebuffer = framebuffers_[image];
    begin.renderArea.extent = swapchain.extent();
    vkCmdBeginRenderPass(cmd, &begin, VK_SUBPASS_CONTENTS_INLINE);
    ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
    vkCmdEndRenderPass(cmd);
}

} // namespace bubble
