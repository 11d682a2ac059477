#include "vk/swapchain.h"

#include "vk/check.h"
#include "vk/context.h"

#include <algorithm>
#include <stdexcept>

namespace bubble::vk {

Swapchain::Swapchain(Context& context, VkSurfaceKHR surface, VkExtent2D desired)
    : context_(context), surface_(surface) {
    VkBool32 supported = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(context.physicalDevice(), context.queueFamily(),
                                                  surface, &supported));
    if (!supported) {
        vkDestroySurfaceKHR(context.instance(), surface_, nullptr);
        throw std::runtime_error("the chosen Vulkan queue cannot present to this window");
    }

    uint32_t count = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(context.physicalDevice(), surface, &count, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(count);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(context.physicalDevice(), surface, &count, formats.data()));
    // Prefer an sRGB format: shaders write linear colour and the hardware encodes it.
    auto pick = formats.front();
    for (const auto& f : formats)
        if ((f.format == VK_FORMAT_B8G8R8A8_SRGB || f.format == VK_FORMAT_R8G8B8A8_SRGB) &&
            f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
            pick = f;
            break;
        }
    format_ = pick.format;
    color_space_ = pick.colorSpace;
    recreate(desired);
}

Swapchain::~Swapchain() {
    vkDeviceWaitIdle(context_.device());
    destroyChain();
    if (swapchain_) vkDestroySwapchainKHR(context_.device(), swapchain_, nullptr);
    vkDestroySurfaceKHR(context_.instance(), surface_, nullptr);
}

void Swapchain::destroyChain() {
    views_.clear();
    render_finished_.clear();
    images_.clear();
}

bool Swapchain::recreate(VkExtent2D desired, const Retire& retire) {
    VkSurfaceCapabilitiesKHR caps;
    VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(context_.physicalDevice(), surface_, &caps));
    VkExtent2D extent = caps.currentExtent;
    if (extent.width == UINT32_MAX) {
        extent.width = std::clamp(desired.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent.height = std::clamp(desired.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    if (extent.width == 0 || extent.height == 0) return false;

    // The old chain's images may still be in flight: its views and semaphores, and the old
    // swapchain itself once the new one is made from it, go when those frames are done.
    struct RetiredChain {
        VkDevice device;
        VkSwapchainKHR swapchain = VK_NULL_HANDLE;
        std::vector<ImageView> views;
        std::vector<Semaphore> render_finished;
        ~RetiredChain() {
            if (swapchain) vkDestroySwapchainKHR(device, swapchain, nullptr);
        }
    };
    auto retired = std::make_shared<RetiredChain>();
    retired->device = context_.device();
    if (!retire) vkDeviceWaitIdle(context_.device());
    retired->views = std::move(views_);
    retired->render_finished = std::move(render_finished_);
    destroyChain();

    uint32_t image_count = caps.minImageCount + 1;
    if (caps.maxImageCount) image_count = std::min(image_count, caps.maxImageCount);

    VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
    info.surface = surface_;
    info.minImageCount = image_count;
    info.imageFormat = format_;
    info.imageColorSpace = color_space_;
    info.imageExtent = extent;
    info.imageArrayLayers = 1;
    // Transfer source where the surface allows: the viewer's screenshots with the panel.
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                      (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
    readable_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    info.presentMode = VK_PRESENT_MODE_FIFO_KHR; // always available
    info.clipped = VK_TRUE;
    info.oldSwapchain = swapchain_;
    VkSwapchainKHR created;
    VK_CHECK(vkCreateSwapchainKHR(context_.device(), &info, nullptr, &created));
    retired->swapchain = swapchain_;
    if (retire) retire([retired]() mutable { retired.reset(); });
    retired.reset(); // without `retire`: now (the device is idle)
    swapchain_ = created;
    extent_ = extent;

    uint32_t count = 0;
    VK_CHECK(vkGetSwapchainImagesKHR(context_.device(), swapchain_, &count, nullptr));
    images_.resize(count);
    VK_CHECK(vkGetSwapchainImagesKHR(context_.device(), swapchain_, &count, images_.data()));
    for (VkImage image : images_) {
        VkImageViewCreateInfo view_info{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        view_info.image = image;
        view_info.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view_info.format = format_;
        view_info.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view;
        VK_CHECK(vkCreateImageView(context_.device(), &view_info, nullptr, &view));
        views_.emplace_back(context_.device(), view);
        VkSemaphoreCreateInfo sem_info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
        VkSemaphore sem;
        VK_CHECK(vkCreateSemaphore(context_.device(), &sem_info, nullptr, &sem));
        render_finished_.emplace_back(context_.device(), sem);
    }
    ++generation_;
    return true;
}

Swapchain::Status Swapchain::acquire(VkSemaphore acquired, uint32_t& image_index) {
    const VkResult result = vkAcquireNextImageKHR(context_.device(), swapchain_, UINT64_MAX, acquired,
                                                  VK_NULL_HANDLE, &image_index);
    if (result == VK_ERROR_OUT_OF_DATE_KHR) return Status::OutOfDate;
    VK_CHECK(result); // VK_SUBOPTIMAL_KHR still signals `acquired`: draw, then recreate on present
    return Status::Ok;
}

Swapchain::Status Swapchain::present(uint32_t image_index) {
    VkSemaphore wait = render_finished_[image_index];
    VkPresentInfoKHR info{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
    info.waitSemaphoreCount = 1;
    info.pWaitSemaphores = &wait;
    info.swapchainCount = 1;
    info.pSwapchains = &swapchain_;
    info.pImageIndices = &image_index;
    const VkResult result = vkQueuePresentKHR(context_.queue(), &info);
    if (result == VK_ERROR_OUT_OF_DATE_KHR || result == VK_SUBOPTIMAL_KHR) return Status::OutOfDate;
    VK_CHECK(result);
    return Status::Ok;
}

} // namespace bubble::vk
