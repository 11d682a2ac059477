#pragma once
// A swapchain over a surface it owns; recreated on resize and on out-of-date/suboptimal results.
#include "vk/handle.h"

#include <functional>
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

    // Hands over a destruction to run once the frames in flight have finished with what it
    // destroys (vk::FrameRing::retire).
    using Retire = std::function<void(std::function<void()>)>;
    // Rebuilds for the new size; false when the size is zero (minimised window). The old
    // chain's images, views and semaphores go through `retire`, so the frame loop does not wait
    // for the device; without it, recreate waits for the device to be idle.
    bool recreate(VkExtent2D desired, const Retire& retire = {});
    // Signals `acquired` when the image is ready to be drawn.
    Status acquire(VkSemaphore acquired, uint32_t& image_index);
    // Waits on the image's own render-finished semaphore.
    Status present(uint32_t image_index);

    VkFormat format() const { return format_; }
    VkExtent2D extent() const { return extent_; }
    uint32_t imageCount() const { return uint32_t(images_.size()); }
    VkImage image(uint32_t i) const { return images_[i]; }
    // Its images can be copied from (screenshots of what is on screen).
    bool readable() const { return readable_; }
    VkImageView view(uint32_t i) const { return views_[i]; }
    VkSemaphore renderFinished(uint32_t i) const { return render_finished_[i]; }
    uint64_t generation() const { return generation_; }

private:
    void destroyChain();

    Context& context_;
    VkSurfaceKHR surface_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    bool readable_ = false;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkColorSpaceKHR color_space_ = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
    VkExtent2D extent_{};
    std::vector<VkImage> images_;
    std::vector<ImageView> views_;
    std::vector<Semaphore> render_finished_;
    uint64_t generation_ = 0;
};

} // namespace bubble::vk
