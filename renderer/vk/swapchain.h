#pragma once
// A swapchain over a surface it owns; recreated on resize and on out-of-date/suboptimal results.
#include "vk/handle.h"

#include <vector>

namespace bubble::vk {

class Context;

class Swapchain {
public:
    enum class Status { Ok, OutOfDate };

    // Takes ownership of `surface`.
    Swapchain(Context& context, VkSurfaceKHR surface, VkExtent2D desired);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // Rebuilds for the new size; false when the size is zero (minimised window).
    bool recreate(VkExtent2D desired);
    // Signals `acquired` when the image is ready to be drawn.
    Status acquire(VkSemaphore acquired, uint32_t& image_index);
    // Waits on the image's own render-finished semaphore.
    Status present(uint32_t image_index);

    VkFormat format() const { return format_; }
    VkExtent2D extent() const { return extent_; }
    uint32_t imageCount() const { return uint32_t(images_.size()); }
    VkImage image(uint32_t i) const { return images_[i]; }
    VkImageView view(uint32_t i) const { return views_[i]; }
    VkSemaphore renderFinished(uint32_t i) const { return render_finished_[i]; }
    uint64_t generation() const { return generation_; }

private:
    void destroyChain();

    Context& context_;
    VkSurfaceKHR surface_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkExtent2D extent_{};
    std::vector<VkImage> images_;
    std::vector<ImageView> views_;
    std::vector<Semaphore> render_finished_;
    uint64_t generation_ = 0;
};

} // namespace bubble::vk
