#pragma once
// What the surface flow needs of a Vulkan device, checked before anything is allocated: a texel
// buffer view spans a whole array (the state, every multigrid level's pressure), a storage
// binding the whole state, and dispatches run a workgroup per 64 cells, or per 8 x 8 tile and
// patch. Users' GPUs differ (NVIDIA's texel buffers end at 2^27 elements: 10k patches at 128
// cells a side is 169M), so each limit is checked by name.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>

namespace bubble {

// Cells of every multigrid level (multigridLevelSides), ghosts included, for `patches`
// patches at n cells a side.
uint64_t fluidCellsAllLevels(uint64_t patches, uint32_t n);

// Throws InputError (bad input for this device: exit 2) naming the limit, what the flow needs,
// what the device has and the largest resolution that fits.
void requireFluidDeviceLimits(const VkPhysicalDeviceLimits& limits, const std::string& device, uint64_t patches,
                              uint32_t resolution);

} // namespace bubble
