#pragma once
// The Vulkan instance, the chosen device and its queue, and one-shot submission.
#include "vk/device_profile.h"
#include "vk/handle.h"

#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace bubble::vk {

struct ContextOptions {
    bool validate = false;              // enable VK_LAYER_KHRONOS_validation
    std::string device;                 // name substring or index; empty: best available
    std::string device_source = "--device"; // where `device` came from, for the error
    std::vector<std::string> instance_extensions; // e.g. what GLFW needs for a surface
    bool present = false;               // enable VK_KHR_swapchain on the device
    bool quiet_validation = false;      // count validation errors without printing them
    // Build pipelines only, capturing the driver's statistics where it has
    // VK_KHR_pipeline_executable_properties (`bubble info --pipelines`): a device that compiles
    // but cannot run (RADV's null hardware) is accepted, and nothing is waited on there.
    bool pipeline_statistics = false;
    // The device profile's name (vk/device_profile.h); empty: the one for the device's type.
    std::string profile;
};

// No Vulkan device fits: the message says what was found and how to get lavapipe.
class NoDeviceError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct PhysicalDeviceSummary {
    uint32_t index;
    std::string name;
    VkPhysicalDeviceType type;
    uint32_t api_version;
    bool usable;
    std::string why_not; // when !usable
    bool compiles_only;  // no memory to run work in (RADV's null hardware): usable for statistics alone
};

// Why a device cannot hold bubble's pipelines, empty when it can: the most descriptors of each
// kind one stage binds (the flow's set, common/fluid.h; uniform texel buffers count as sampled
// images) against the device's per-stage limits, and the film's dual-source blend.
std::string descriptorShortfall(const VkPhysicalDeviceLimits& limits, const VkPhysicalDeviceFeatures& features);

const char* deviceTypeName(VkPhysicalDeviceType type);
std::string versionString(uint32_t api_version);
// True when validation is requested by environment (BUBBLE_VALIDATE=1).
bool validationRequestedByEnvironment();

class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physicalDevice() const { return physical_device_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queueFamily() const { return queue_family_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    const VkPhysicalDeviceDriverProperties& driverProperties() const { return driver_; }
    const std::vector<PhysicalDeviceSummary>& devicesFound() const { return devices_found_; }
    // The device-tuned choices in use: ContextOptions::profile's, else the device type's.
    const DeviceProfile& profile() const { return *profile_; }
    bool validationEnabled() const { return validation_enabled_; }
    // False on a device that compiles but cannot run work (ContextOptions::pipeline_statistics).
    bool canRun() const { return memory_.memoryHeapCount > 0; }
    // What every pipeline is made with: the cache (kept on disk between runs, except where
    // statistics are captured, which a cached pipeline may not carry), and the statistics flags.
    VkPipelineCache pipelineCache() const { return pipeline_cache_; }
    VkPipelineCreateFlags pipelineCreateFlags() const { return pipeline_create_flags_; }
    bool capturesStatistics() const { return pipeline_create_flags_ != 0; }

    // Number of validation-layer errors reported so far, and the last message.
    uint32_t validationErrorCount() const;
    std::string lastValidationMessage() const;

    uint32_t findMemoryType(uint32_t type_bits, VkMemoryPropertyFlags required,
                            VkMemoryPropertyFlags preferred = 0) const;

    // Records with `record`, submits, and waits for the fence.
    void submitOnce(const std::function<void(VkCommandBuffer)>& record);
    void waitIdle() const;

    // Nanoseconds per timestamp tick.
    double timestampPeriodNs() const { return properties_.limits.timestampPeriod; }

    struct Messenger; // validation callback state, shared with the C callback

private:
    void createInstance(const ContextOptions& options);
    void pickPhysicalDevice(const ContextOptions& options);
    void createDevice(const ContextOptions& options);
    void destroy();

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    std::unique_ptr<Messenger> messenger_state_;
    VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    uint32_t queue_family_ = 0;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceDriverProperties driver_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    const DeviceProfile* profile_ = nullptr;
    std::vector<PhysicalDeviceSummary> devices_found_;
    bool validation_enabled_ = false;
    VkPipelineCache pipeline_cache_ = VK_NULL_HANDLE;
    std::string pipeline_cache_path_; // where the cache is kept between runs (vk/pipeline_cache.h)
    VkPipelineCreateFlags pipeline_create_flags_ = 0;
    CommandPool one_shot_pool_;
};

} // namespace bubble::vk
