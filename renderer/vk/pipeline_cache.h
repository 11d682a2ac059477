#pragma once
// The pipeline cache kept on disk between runs, so a driver that compiles shaders for real (a
// GPU's) does so once per driver, not once per run: one file per device and driver under
// $XDG_CACHE_HOME/bubble (else ~/.cache/bubble). A file that is unreadable, corrupt or another
// device's is ignored, and a cache that cannot be written is skipped: the cache only saves time.
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

namespace bubble::vk {

// Where the cache of the device with these properties lives; empty when there is no cache folder
// (neither XDG_CACHE_HOME nor HOME set).
std::string pipelineCachePath(const VkPhysicalDeviceProperties& properties);

// The cache file's bytes when its header is Vulkan's version one for this very device (vendor,
// device and pipelineCacheUUID), else nothing.
std::vector<unsigned char> readPipelineCache(const std::string& path, const VkPhysicalDeviceProperties& properties);

// The cache's data written to `path` (its folder made), atomically; false when it could not be.
bool writePipelineCache(VkDevice device, VkPipelineCache cache, const std::string& path);

} // namespace bubble::vk
