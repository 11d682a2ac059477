#include "vk/context.h"

#include "vk/check.h"
#include "vk/pipeline_cache.h"

#include "common/burst.h"
#include "common/fluid.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace bubble::vk {

struct Context::Messenger {
    std::atomic<uint32_t> errors{0};
    bool quiet = false;
    mutable std::mutex mutex;
    std::string last_message;
};

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL onValidationMessage(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* state = static_cast<Context::Messenger*>(user);
    const bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    if (is_error) state->errors.fetch_add(1);
    {
        std::lock_guard lock(state->mutex);
        state->last_message = data->pMessage ? data->pMessage : "";
    }
    if (!state->quiet)
        std::fprintf(stderr, "bubble: vulkan %s: %s\n", is_error ? "validation error" : "warning",
                     data->pMessage);
    return VK_FALSE;
}

int deviceTypeRank(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
        return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
        return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
        return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
        return 3;
    default:
        return 4;
    }
}

bool hasLayer(const char* name) {
    uint32_t count = 0;
    vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> layers(count);
    vkEnumerateInstanceLayerProperties(&count, layers.data());
    return std::any_of(layers.begin(), layers.end(),
                       [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
    uint32_t count = 0;
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, nullptr);
    std::vector<VkExtensionProperties> extensions(count);
    vkEnumerateDeviceExtensionProperties(device, nullptr, &count, extensions.data());
    return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

// A queue family that does graphics and compute (and so transfer) and timestamps.
int findUniversalQueue(VkPhysicalDevice device) {
    uint32_t count = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
    std::vector<VkQueueFamilyProperties> families(count);
    vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
    for (uint32_t i = 0; i < count; ++i) {
        const auto flags = families[i].queueFlags;
        if ((flags & VK_QUEUE_GRAPHICS_BIT) && (flags & VK_QUEUE_COMPUTE_BIT) &&
            families[i].timestampValidBits > 0)
            return int(i);
    }
    return -1;
}

bool containsIgnoringCase(const std::string& text, const std::string& part) {
    auto lower = [](std::string s) {
        for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
        return s;
    };
    return lower(text).find(lower(part)) != std::string::npos;
}

} // namespace

std::string descriptorShortfall(const VkPhysicalDeviceLimits& limits, const VkPhysicalDeviceFeatures& features) {
    struct Need {
        const char* limit;
        uint32_t have;
        uint32_t need;
        const char* what;
    };
    const Need needs[] = {
        // The flow's storage bindings, and its texel bindings' arrays again as storage (one set
        // layout for every device profile: which of the two a pass reads is a constant).
        {"maxPerStageDescriptorStorageBuffers", limits.maxPerStageDescriptorStorageBuffers,
         std::max<uint32_t>(BUBBLE_STORAGE_BINDINGS + BUBBLE_BINDINGS - BUBBLE_BINDING_READS, BUBBLE_BURST_BINDINGS), "storage buffers"},
        {"maxPerStageDescriptorSampledImages", limits.maxPerStageDescriptorSampledImages,
         BUBBLE_BINDING_CONSTANTS - BUBBLE_STORAGE_BINDINGS, "uniform texel buffers"},
        {"maxPerStageDescriptorUniformBuffers", limits.maxPerStageDescriptorUniformBuffers, BUBBLE_BINDING_READS - BUBBLE_BINDING_CONSTANTS,
         "uniform buffers"},
        {"maxPerStageResources", limits.maxPerStageResources, BUBBLE_BINDINGS, "descriptors"},
    };
    for (const Need& n : needs)
        if (n.have < n.need)
            return std::string(n.limit) + " is " + std::to_string(n.have) + " where the flow binds " + std::to_string(n.need) + " " +
                   n.what + " a stage";
    if (!features.dualSrcBlend || limits.maxFragmentDualSrcAttachments < 1)
        return "no dualSrcBlend (the film blends its transmittance as a second fragment output)";
    return {};
}

const char* deviceTypeName(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
        return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
        return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
        return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
        return "CPU";
    default:
        return "other";
    }
}

std::string versionString(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
           "." + std::to_string(VK_API_VERSION_PATCH(v));
}

bool validationRequestedByEnvironment() {
    const char* env = std::getenv("BUBBLE_VALIDATE");
    return env && *env && std::strcmp(env, "0") != 0;
}

Context::Context(const ContextOptions& options) : messenger_state_(std::make_unique<Messenger>()) {
    messenger_state_->quiet = options.quiet_validation;
    try {
        createInstance(options);
        pickPhysicalDevice(options);
        createDevice(options);
    } catch (...) {
        destroy();
        throw;
    }
}

Context::~Context() { destroy(); }

void Context::destroy() {
    if (device_) {
        if (canRun()) vkDeviceWaitIdle(device_); // on a compile-only device nothing ran (and the wait crashes)
        one_shot_pool_.reset();
        if (pipeline_cache_) {
            writePipelineCache(device_, pipeline_cache_, pipeline_cache_path_);
            vkDestroyPipelineCache(device_, pipeline_cache_, nullptr);
            pipeline_cache_ = VK_NULL_HANDLE;
        }
        vkDestroyDevice(device_, nullptr);
        device_ = VK_NULL_HANDLE;
    }
    if (messenger_) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroy) destroy(instance_, messenger_, nullptr);
        messenger_ = VK_NULL_HANDLE;
    }
    if (instance_) {
        vkDestroyInstance(instance_, nullptr);
        instance_ = VK_NULL_HANDLE;
    }
}

void Context::createInstance(const ContextOptions& options) {
    validation_enabled_ = options.validate || validationRequestedByEnvironment();
    if (validation_enabled_ && !hasLayer(kValidationLayer))
        throw NoDeviceError("validation was requested but VK_LAYER_KHRONOS_validation is not "
                            "installed (Debian package vulkan-validationlayers)");

    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "bubble";
    app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
    app.pEngineName = "bubble";
    app.apiVersion = VK_API_VERSION_1_3;

    std::vector<const char*> extensions;
    for (const auto& e : options.instance_extensions) extensions.push_back(e.c_str());
    if (validation_enabled_) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    std::vector<const char*> layers;
    if (validation_enabled_) layers.push_back(kValidationLayer);

    VkDebugUtilsMessengerCreateInfoEXT messenger_info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger_info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                     VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                 VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger_info.pfnUserCallback = onValidationMessage;
    messenger_info.pUserData = messenger_state_.get();

    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    info.enabledLayerCount = uint32_t(layers.size());
    info.ppEnabledLayerNames = layers.data();
    // Synchronization validation too: a missing or too weak barrier between passes is a
    // validation error like any other (lavapipe happens to run passes in order; GPUs do not).
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    features.pNext = &messenger_info; // the messenger also covers create/destroy instance
    if (validation_enabled_) info.pNext = &features;

    VkResult result = vkCreateInstance(&info, nullptr, &instance_);
    if (result == VK_ERROR_INCOMPATIBLE_DRIVER || result == VK_ERROR_INITIALIZATION_FAILED)
        throw NoDeviceError("no Vulkan 1.3 driver found (" + std::string(resultName(result)) +
                            "); install mesa-vulkan-drivers for the lavapipe CPU device");
    VK_CHECK(result);

    if (validation_enabled_) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        VK_CHECK(create(instance_, &messenger_info, nullptr, &messenger_));
    }
}

void Context::pickPhysicalDevice(const ContextOptions& options) {
    uint32_t count = 0;
    VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, nullptr));
    std::vector<VkPhysicalDevice> devices(count);
    VK_CHECK(vkEnumeratePhysicalDevices(instance_, &count, devices.data()));

    for (uint32_t i = 0; i < count; ++i) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(devices[i], &props);
        VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
        vkGetPhysicalDeviceFeatures2(devices[i], &features);

        VkPhysicalDeviceMemoryProperties memory;
        vkGetPhysicalDeviceMemoryProperties(devices[i], &memory);
        PhysicalDeviceSummary summary{i, props.deviceName, props.deviceType, props.apiVersion, true, {}, memory.memoryHeapCount == 0};
        if (summary.compiles_only && !options.pipeline_statistics)
            summary.why_not = "no memory heaps: it compiles pipelines but cannot run them (bubble info --pipelines only)";
        else if (props.apiVersion < VK_API_VERSION_1_3)
            summary.why_not = "Vulkan " + versionString(props.apiVersion) + " < 1.3";
        else if (!f13.dynamicRendering || !f13.synchronization2 || !f13.maintenance4)
            summary.why_not = "no dynamicRendering/synchronization2/maintenance4";
        else if (std::string shortfall = descriptorShortfall(props.limits, features.features); !shortfall.empty())
            summary.why_not = shortfall;
        else if (findUniversalQueue(devices[i]) < 0)
            summary.why_not = "no graphics+compute queue with timestamps";
        else if (options.present && !hasDeviceExtension(devices[i], VK_KHR_SWAPCHAIN_EXTENSION_NAME))
            summary.why_not = "no VK_KHR_swapchain";
        summary.usable = summary.why_not.empty();
        devices_found_.push_back(summary);
    }

    auto describeFound = [&] {
        std::string s;
        for (const auto& d : devices_found_)
            s += "\n  [" + std::to_string(d.index) + "] " + d.name + " (" + deviceTypeName(d.type) +
                 ", Vulkan " + versionString(d.api_version) + ")" +
                 (d.usable ? "" : ": unusable, " + d.why_not);
        return s.empty() ? std::string("\n  (no devices)") : s;
    };

    const PhysicalDeviceSummary* chosen = nullptr;
    if (!options.device.empty()) {
        const bool is_index = std::all_of(options.device.begin(), options.device.end(),
                                          [](char c) { return c >= '0' && c <= '9'; });
        for (const auto& d : devices_found_) {
            const bool match = is_index ? d.index == uint32_t(std::stoul(options.device)) : containsIgnoringCase(d.name, options.device);
            if (match) {
                chosen = &d;
                break;
            }
        }
        if (!chosen)
            throw NoDeviceError("no Vulkan device matches " + options.device_source + " '" + options.device +
                                "'; found:" + describeFound());
        if (!chosen->usable)
            throw NoDeviceError("Vulkan device '" + chosen->name + "' cannot be used: " +
                                chosen->why_not + "; found:" + describeFound());
    } else {
        for (const auto& d : devices_found_)
            if (d.usable && (!chosen || deviceTypeRank(d.type) < deviceTypeRank(chosen->type)))
                chosen = &d;
        if (!chosen)
            throw NoDeviceError("no usable Vulkan device; found:" + describeFound() +
                                "\ninstall mesa-vulkan-drivers for lavapipe, the CPU Vulkan device");
    }
    physical_device_ = devices[chosen->index];
    queue_family_ = uint32_t(findUniversalQueue(physical_device_));
}

void Context::createDevice(const ContextOptions& options) {
    driver_ = {VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
    VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver_};
    vkGetPhysicalDeviceProperties2(physical_device_, &props2);
    properties_ = props2.properties;
    vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_);
    profile_ = options.profile.empty() ? &defaultDeviceProfile(properties_.deviceType) : findDeviceProfile(options.profile);
    if (!profile_) throw std::invalid_argument("no device profile '" + options.profile + "'; the profiles: " + deviceProfileNames());

    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(physical_device_, &supported);

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = queue_family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;

    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    f13.dynamicRendering = VK_TRUE;
    f13.synchronization2 = VK_TRUE;
    f13.maintenance4 = VK_TRUE; // glslang's vulkan1.3 target emits LocalSizeId
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
    f12.hostQueryReset = VK_TRUE;
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    features.features.samplerAnisotropy = supported.samplerAnisotropy;
    features.features.shaderFloat64 = supported.shaderFloat64;
    features.features.dualSrcBlend = VK_TRUE; // descriptorShortfall checked it
    features.features.fillModeNonSolid = supported.fillModeNonSolid;

    std::vector<const char*> extensions;
    if (options.present) extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);
    VkPhysicalDevicePipelineExecutablePropertiesFeaturesKHR executables{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PIPELINE_EXECUTABLE_PROPERTIES_FEATURES_KHR};
    if (options.pipeline_statistics && hasDeviceExtension(physical_device_, VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME)) {
        VkPhysicalDeviceFeatures2 query{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &executables};
        vkGetPhysicalDeviceFeatures2(physical_device_, &query);
        if (executables.pipelineExecutableInfo) {
            extensions.push_back(VK_KHR_PIPELINE_EXECUTABLE_PROPERTIES_EXTENSION_NAME);
            executables.pNext = features.pNext;
            features.pNext = &executables;
            pipeline_create_flags_ = VK_PIPELINE_CREATE_CAPTURE_STATISTICS_BIT_KHR;
        }
    }

    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &features};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue_info;
    info.enabledExtensionCount = uint32_t(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();
    VK_CHECK(vkCreateDevice(physical_device_, &info, nullptr, &device_));
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    if (!options.pipeline_statistics) {
        pipeline_cache_path_ = pipelineCachePath(properties_);
        const std::vector<unsigned char> saved = readPipelineCache(pipeline_cache_path_, properties_);
        VkPipelineCacheCreateInfo cache_info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
        cache_info.initialDataSize = saved.size();
        cache_info.pInitialData = saved.data();
        if (vkCreatePipelineCache(device_, &cache_info, nullptr, &pipeline_cache_) != VK_SUCCESS) {
            cache_info.initialDataSize = 0; // a driver may still refuse what it wrote: start afresh
            VK_CHECK(vkCreatePipelineCache(device_, &cache_info, nullptr, &pipeline_cache_));
        }
    }

    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    pool_info.queueFamilyIndex = queue_family_;
    VkCommandPool pool;
    VK_CHECK(vkCreateCommandPool(device_, &pool_info, nullptr, &pool));
    one_shot_pool_ = CommandPool(device_, pool);
}

uint32_t Context::validationErrorCount() const { return messenger_state_->errors.load(); }

std::string Context::lastValidationMessage() const {
    std::lock_guard lock(messenger_state_->mutex);
    return messenger_state_->last_message;
}

uint32_t Context::findMemoryType(uint32_t type_bits, VkMemoryPropertyFlags required,
                                 VkMemoryPropertyFlags preferred) const {
    int fallback = -1;
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        if (!(type_bits & (1u << i))) continue;
        const auto flags = memory_.memoryTypes[i].propertyFlags;
        if ((flags & required) != required) continue;
        if ((flags & preferred) == preferred) return i;
        if (fallback < 0) fallback = int(i);
    }
    if (fallback < 0) throw std::runtime_error("no Vulkan memory type has the required properties");
    return uint32_t(fallback);
}

void Context::submitOnce(const std::function<void(VkCommandBuffer)>& record) {
    VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    alloc.commandPool = one_shot_pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    VkCommandBuffer cmd;
    VK_CHECK(vkAllocateCommandBuffers(device_, &alloc, &cmd));
    struct FreeOnExit {
        VkDevice device;
        VkCommandPool pool;
        VkCommandBuffer cmd;
        ~FreeOnExit() { vkFreeCommandBuffers(device, pool, 1, &cmd); }
    } free_on_exit{device_, one_shot_pool_, cmd};

    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
    record(cmd);
    VK_CHECK(vkEndCommandBuffer(cmd));

    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence raw_fence;
    VK_CHECK(vkCreateFence(device_, &fence_info, nullptr, &raw_fence));
    Fence fence(device_, raw_fence);
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VK_CHECK(vkQueueSubmit(queue_, 1, &submit, fence));
    VK_CHECK(vkWaitForFences(device_, 1, &raw_fence, VK_TRUE, UINT64_MAX));
}

void Context::waitIdle() const { VK_CHECK(vkDeviceWaitIdle(device_)); }

} // namespace bubble::vk
