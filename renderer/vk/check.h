#pragma once
// VK_CHECK stays on in release builds: a failed call throws with the result, expression and place.
#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace bubble::vk {

const char* resultName(VkResult result);

class VulkanError : public std::runtime_error {
public:
    VulkanError(VkResult result, const char* expression, const char* file, int line);
    VkResult result() const { return result_; }

private:
    VkResult result_;
};

} // namespace bubble::vk

#define VK_CHECK(expr)                                                                             \
    do {                                                                                           \
        VkResult vk_check_result_ = (expr);                                                        \
        if (vk_check_result_ < 0)                                                                  \
            throw ::bubble::vk::VulkanError(vk_check_result_, #expr, __FILE__, __LINE__);          \
    } while (0)
