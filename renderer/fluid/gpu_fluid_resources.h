#pragma once
// What the GPU solver holds: the state, pressure and control buffers, the grid's arrays as
// texel views, and the descriptor sets that bind them in fluid.h's layout, one per choice of
// state buffers a pass reads and writes.
#include "fluid/fluid_grid.h"
#include "fluid/multigrid_schedule.h"
#include "vk/buffer.h"
#include "vk/device_profile.h"
#include "vk/handle.h"

#include <compare>
#include <map>
#include <vector>

namespace bubble {

namespace vk {
class Context;
}

// Workgroups of a 1-D pass over `items`, and 8 x 8 tiles along a side of `cells`.
constexpr uint32_t groupsFor(size_t items) { return uint32_t((items + BUBBLE_FLUID_WORKGROUP - 1) / BUBBLE_FLUID_WORKGROUP); }
constexpr uint32_t tilesFor(uint32_t cells) { return (cells + BUBBLE_FLUID_TILE - 1) / BUBBLE_FLUID_TILE; }
// A pass over the grid's interior cells: 8 x 8 tiles per patch, a workgroup each.
inline glm::uvec3 interiorGroups(const FluidGrid& grid) { return {tilesFor(grid.n), tilesFor(grid.n), grid.patches}; }
// A pass over the interior cells of a level of n cells a side in columns of the profile's
// column_rows cells (fluid/columns.h): tiles of 8 x column_tile columns per patch.
inline glm::uvec3 columnGroups(uint32_t n, uint32_t patches, const vk::DeviceProfile& profile) {
    const uint32_t column_rows = (n + profile.column_rows - 1) / profile.column_rows;
    return {tilesFor(n), (column_rows + profile.column_tile - 1) / profile.column_tile, patches};
}
// The workgroups of a pass over the whole finest level, its ghost entries too (fluid.h's
// multigridRows): where the V-cycle's last smoothing covers it in one dispatch.
inline uint32_t wholeFinestLevelGroups(const FluidGrid& grid) {
    return tilesFor(grid.n) * tilesFor(gpu::multigridRows(grid.n)) * grid.patches;
}

// The flow's descriptor set layout (fluid.h's bindings), which every flow kernel's pipeline uses.
vk::DescriptorSetLayout makeFluidSetLayout(VkDevice device);

class GpuFluidResources {
public:
    static constexpr int kStateBuffers = 5;

    // Which state buffers a pass binds: in (read and written in place), out, b and c (read);
    // flip_pressure swaps the two pressure buffers.
    struct Binding {
        int in = 0, out = 0, b = 0, c = 0;
        bool flip_pressure = false;
        auto operator<=>(const Binding&) const = default;
    };

    GpuFluidResources(vk::Context& context, const FluidGrid& grid, const MultigridSchedule& schedule);

    VkDescriptorSetLayout setLayout() const { return set_layout_; }
    VkDescriptorSet set(const Binding& binding);
    // The buffer at storage binding `index` (fluid.h) of the set for `binding`.
    const vk::Buffer& storageBuffer(const Binding& binding, uint32_t index) const;
    size_t bytes() const;

    vk::Buffer state[kStateBuffers];
    // pressure, pressure_b and rhs hold every multigrid level.
    vk::Buffer pressure, pressure_b, pressure_previous, rhs, partials, control, schedule;
    // What the host reads of the control buffer (the solve's figures, single_args): the buffer
    // itself where it is host-visible, else its copy (the device profile's control_on_device),
    // which copyControlForHost records.
    const gpu::SolverControl& hostControl() const;
    void copyControlForHost(VkCommandBuffer cmd) const;
    // The grid's geometry again (rebuildFluidGeometry), into the same buffers: every set and
    // view stays valid.
    void uploadGeometry(const FluidGrid& grid);
    // A new geometry's V-cycle (its coarsest solve may take another number of sweeps).
    void uploadSchedule(const MultigridSchedule& multigrid);
    // The multigrid's operator (the grid's Laplace-Beltrami until the film's solve builds its
    // own) and the film's cell coefficients, every level.
    vk::Buffer operator_stencils, cell_coefficients;
    vk::Buffer aggregates; // the aggregate levels' tables and operator entries (FluidGrid::aggregates)

private:
    vk::Context& context_;
    vk::Buffer control_host_; // where the control buffer is device-local
    vk::Buffer cell_pos_, cell_inv_, cell_pu_, cell_pv_, face_u_, face_v_, coef_, edges_, ghosts_, sources_;
    vk::BufferView state_views_[kStateBuffers], pressure_view_, pressure_b_view_, rhs_view_, operator_view_,
        cell_coefficients_view_;
    static constexpr size_t kGridViews = 10; // cell_pos_ .. sources_, in binding order
    vk::BufferView grid_views_[kGridViews];
    const vk::Buffer* grid_buffers_[kGridViews] = {}; // what they view
    vk::DescriptorSetLayout set_layout_;
    std::vector<vk::DescriptorPool> pools_; // a new one when the last is full
    uint32_t sets_in_last_pool_ = 0;
    std::map<Binding, VkDescriptorSet> sets_;
};

} // namespace bubble
