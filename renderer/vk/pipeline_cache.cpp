#include "vk/pipeline_cache.h"

#include "base/atomic_file.h"
#include "base/input_file.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace bubble::vk {

namespace {

// A cache far larger than every pipeline bubble builds is not ours.
constexpr uint64_t kMaxCacheBytes = 256ull << 20;

} // namespace

std::string pipelineCachePath(const VkPhysicalDeviceProperties& properties) {
    namespace fs = std::filesystem;
    fs::path folder;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) folder = fs::path(xdg) / "bubble";
    else if (const char* home = std::getenv("HOME"); home && *home) folder = fs::path(home) / ".cache" / "bubble";
    else return {};
    char name[96];
    std::snprintf(name, sizeof name, "pipelines-%04x-%04x-%08x-", properties.vendorID, properties.deviceID, properties.driverVersion);
    std::string file = name;
    for (uint8_t byte : properties.pipelineCacheUUID) {
        char hex[3];
        std::snprintf(hex, sizeof hex, "%02x", byte);
        file += hex;
    }
    return (folder / (file + ".bin")).string();
}

std::vector<unsigned char> readPipelineCache(const std::string& path, const VkPhysicalDeviceProperties& properties) {
    std::vector<unsigned char> bytes;
    if (path.empty() || !readInputFile(path, "a pipeline cache", kMaxCacheBytes, bytes).empty()) return {};
    // VkPipelineCacheHeaderVersionOne: header size, version, vendor, device, the cache's UUID.
    uint32_t header_size = 0, version = 0, vendor = 0, device = 0;
    if (bytes.size() < 16 + VK_UUID_SIZE) return {};
    std::memcpy(&header_size, bytes.data(), 4);
    std::memcpy(&version, bytes.data() + 4, 4);
    std::memcpy(&vendor, bytes.data() + 8, 4);
    std::memcpy(&device, bytes.data() + 12, 4);
    if (header_size < 16 + VK_UUID_SIZE || header_size > bytes.size() || version != VK_PIPELINE_CACHE_HEADER_VERSION_ONE ||
        vendor != properties.vendorID || device != properties.deviceID ||
        std::memcmp(bytes.data() + 16, properties.pipelineCacheUUID, VK_UUID_SIZE) != 0)
        return {};
    return bytes;
}

bool writePipelineCache(VkDevice device, VkPipelineCache cache, const std::string& path) {
    if (path.empty() || cache == VK_NULL_HANDLE) return false;
    size_t size = 0;
    if (vkGetPipelineCacheData(device, cache, &size, nullptr) != VK_SUCCESS || size == 0) return false;
    std::string bytes(size, '\0');
    if (vkGetPipelineCacheData(device, cache, &size, bytes.data()) != VK_SUCCESS) return false;
    bytes.resize(size);
    try {
        std::error_code ec;
        std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
        if (ec) return false;
        writeFileAtomically(path, bytes);
    } catch (const FileWriteError&) {
        return false;
    }
    return true;
}

} // namespace bubble::vk
