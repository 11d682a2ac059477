#pragma once
// Every choice that was tuned for one kind of device, in one table per device class: chosen at
// start from the device's type (VkPhysicalDeviceProperties::deviceType), or named with
// `--profile`. The flow's shaders take theirs as specialization constants (one SPIR-V for all
// profiles); none of them changes the scheme, so every profile computes the same flow, within
// rounding (tests/gpu/fluid_gpu_test.cpp runs it under each).
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

namespace bubble::vk {

struct DeviceProfile {
    const char* name;
    const char* description;

    // The flow's stencil passes over interior cells (fluid/columns.h): cells per invocation,
    // marching up a column (1 to 4, specialization constant 4), and rows of columns per
    // workgroup of 8 columns a row (constant 2). CPU drivers load a column's stencil once for
    // its four cells; a GPU keeps a column's windows in registers, and four cells of the film's
    // update take all 256 of them.
    uint32_t column_rows;
    uint32_t column_tile;
    // What stencils read through uniform texel buffers (CPU drivers fetch a texel for all lanes
    // at once, where a storage load runs lane by lane), else through plain storage loads
    // (constant 5).
    bool texel_reads;

    // The multigrid's coarse cycle in one workgroup (gpu_solver.cpp's coarseCycleLevel): a level
    // joins it with at most coarse_cycle_items items (cells and ghosts), or
    // coarse_cycle_ghostly_items where its ghosts outnumber its cells; a coarsest level of more
    // than coarse_cycle_max_items is swept by dispatches over the whole device instead. A level
    // of split_level_cells interior cells or more takes two dispatches (interior, ghosts).
    // The coarse cycle's one workgroup: this many invocations (a multiple of 8; at most the
    // device's maxComputeWorkGroupInvocations, which caps it).
    uint32_t coarse_cycle_invocations;
    uint32_t coarse_cycle_items;
    uint32_t coarse_cycle_ghostly_items;
    uint32_t coarse_cycle_max_items;
    uint32_t split_level_cells;

    // The flow's control buffer (fluid.h's SolverControl: the step's constants, the solve's
    // figures, a hundred dispatches' arguments) in device-local memory, the host reading its
    // figures from a small host-visible copy made at the end of each submission; else
    // host-visible itself (a CPU driver's memory is the host's: the copy would cost a pass).
    bool control_on_device;

    // The renderer: the background kept between frames while the view holds still (a copy
    // instead of drawing the sky), the samples only within the film's bounds on screen, and the
    // sun's highlight in passes of its own over the triangles the host finds it can reach
    // (render/highlight_reach.h). Each gives the same picture.
    bool keep_background;
    bool samples_in_film_bounds;
    bool highlight_apart;
    // The viewer's default cells per patch side.
    uint32_t viewer_resolution;
};

// The profiles, the CPU driver's first.
const std::vector<DeviceProfile>& deviceProfiles();
// The one of that name, or nullptr.
const DeviceProfile* findDeviceProfile(const std::string& name);
// The profile names, comma-separated, for messages.
std::string deviceProfileNames();
// The profile for a device of this type: CPU drivers (lavapipe) the CPU one, integrated GPUs
// theirs, every other GPU the discrete one.
const DeviceProfile& defaultDeviceProfile(VkPhysicalDeviceType type);

} // namespace bubble::vk
