#include "vk/check.h"

namespace bubble::vk {

const char* resultName(VkResult result) {
    switch (result) {
#define BUBBLE_RESULT_CASE(r)                                                                      \
    case r:                                                                                        \
        return #r;
        BUBBLE_RESULT_CASE(VK_SUCCESS)
        BUBBLE_RESULT_CASE(VK_NOT_READY)
        BUBBLE_RESULT_CASE(VK_TIMEOUT)
        BUBBLE_RESULT_CASE(VK_INCOMPLETE)
        BUBBLE_RESULT_CASE(VK_SUBOPTIMAL_KHR)
        BUBBLE_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        BUBBLE_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        BUBBLE_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
        BUBBLE_RESULT_CASE(VK_ERROR_DEVICE_LOST)
        BUBBLE_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
        BUBBLE_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        BUBBLE_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
        BUBBLE_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        BUBBLE_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
        BUBBLE_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        BUBBLE_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
        BUBBLE_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
        BUBBLE_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
        BUBBLE_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef BUBBLE_RESULT_CASE
    default:
        return "VK_ERROR_(unknown)";
    }
}

VulkanError::VulkanError(VkResult result, const char* expression, const char* file, int line)
    : std::runtime_error(std::string(resultName(result)) + " from " + expression + " at " + file +
                         ":" + std::to_string(line)),
      result_(result) {}

} // namespace bubble::vk
