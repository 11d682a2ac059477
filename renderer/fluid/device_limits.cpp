#include "fluid/device_limits.h"

#include "common/fluid.h"
#include "fluid/fluid_grid.h"
#include "scene/input_error.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <stdexcept>

namespace bubble {

uint64_t fluidCellsAllLevels(uint64_t patches, uint32_t n) {
    uint64_t cells = 0;
    for (uint32_t m : multigridLevelSides(n)) cells += patches * (m + 2) * (m + 2);
    return cells;
}

void requireFluidDeviceLimits(const VkPhysicalDeviceLimits& limits, const std::string& device, uint64_t patches,
                              uint32_t resolution) {
    struct Need {
        const char* limit;
        uint64_t have;
        uint64_t (*need)(uint64_t patches, uint32_t n);
    };
    const Need needs[] = {
        // The texel views: every multigrid level's pressure (and the aggregate level's, one a
        // patch), every plane of the state.
        {"maxTexelBufferElements", limits.maxTexelBufferElements,
         [](uint64_t p, uint32_t n) { return std::max(fluidCellsAllLevels(p, n) + p, p * (n + 2) * (n + 2) * BUBBLE_STATE_PLANES); }},
        {"maxStorageBufferRange", limits.maxStorageBufferRange,
         [](uint64_t p, uint32_t n) { return p * (n + 2) * (n + 2) * BUBBLE_STATE_PLANES * sizeof(glm::vec4); }},
        {"maxComputeWorkGroupCount[0]", limits.maxComputeWorkGroupCount[0],
         [](uint64_t p, uint32_t n) { return (p * (n + 2) * (n + 2) + BUBBLE_FLUID_WORKGROUP - 1) / BUBBLE_FLUID_WORKGROUP; }},
        {"maxComputeWorkGroupCount[2]", limits.maxComputeWorkGroupCount[2], [](uint64_t p, uint32_t) { return p; }},
    };
    for (const Need& need : needs) {
        const uint64_t wanted = need.need(patches, resolution);
        if (wanted <= need.have) continue;
        uint32_t fits = 0;
        for (uint32_t n = resolution; n >= 16 && !fits; n -= 2)
            if (need.need(patches, n) <= need.have) fits = n;
        throw InputError(std::string("the flow on ") + std::to_string(patches) + " patches at " + std::to_string(resolution) +
                         " cells a side needs " + need.limit + " of " + std::to_string(wanted) + "; " +
                         device + " has " + std::to_string(need.have) +
                         (fits ? " (--resolution " + std::to_string(fits) + " fits)" : " (no resolution fits: use fewer patches)"));
    }
    const uint32_t invocations = BUBBLE_FLUID_WORKGROUP;
    if (limits.maxComputeWorkGroupInvocations < invocations || limits.maxComputeWorkGroupSize[0] < invocations ||
        limits.maxComputeWorkGroupSize[1] < BUBBLE_FLUID_TILE)
        throw std::runtime_error(device + " runs fewer than " +
                                 std::to_string(invocations) + " compute invocations a workgroup, which the flow needs");
}

} // namespace bubble
