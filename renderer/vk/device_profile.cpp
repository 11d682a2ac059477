#include "vk/device_profile.h"

namespace bubble::vk {

const std::vector<DeviceProfile>& deviceProfiles() {
    // The CPU driver's row holds the choices measured on lavapipe (docs/performance.md, "What
    // makes the flow fast" and "What makes headless frames fast"). The GPUs': one cell an
    // invocation in workgroups of 8 x 8 (a wave64 or two wave32s, registers low enough for
    // several waves a SIMD: docs/performance.md's RADV table), plain storage loads, the coarse
    // cycle in a workgroup of 256 (a compute unit's four SIMDs, where 64 leave three idle), the control
    // buffer in device-local memory, the sky
    // drawn every frame, the samples over the whole frame, and the highlight in the film's
    // passes (the host's search for its triangles would cost more than the look-ups it saves).
    static const std::vector<DeviceProfile> profiles = {
        {"cpu", "CPU drivers (lavapipe): columns of 4 cells, texel reads, the background kept", 4, 4, true,
         64, 1024, 2048, 8192, 2048, false, true, true, true, 32},
        {"discrete", "discrete GPUs: a cell an invocation in 8 x 8 workgroups, storage reads", 1, 8, false,
         256, 1024, 2048, 8192, 2048, true, false, false, false, 64},
        {"integrated", "integrated GPUs: as the discrete ones", 1, 8, false,
         256, 1024, 2048, 8192, 2048, true, false, false, false, 64},
    };
    return profiles;
}

const DeviceProfile* findDeviceProfile(const std::string& name) {
    for (const DeviceProfile& profile : deviceProfiles())
        if (name == profile.name) return &profile;
    return nullptr;
}

std::string deviceProfileNames() {
    std::string names;
    for (const DeviceProfile& profile : deviceProfiles()) names += (names.empty() ? "" : ", ") + std::string(profile.name);
    return names;
}

const DeviceProfile& defaultDeviceProfile(VkPhysicalDeviceType type) {
    switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return *findDeviceProfile("cpu");
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return *findDeviceProfile("integrated");
    default: return *findDeviceProfile("discrete");
    }
}

} // namespace bubble::vk
