#pragma once
// The surface flow on the GPU: the passes of fluid_kernels.h as compute pipelines over one
// descriptor layout, the pressure solve's convergence decided on the GPU (indirect dispatch),
// GPU timestamps per step.
#include "fluid/fluid_solver.h"
#include "vk/buffer.h"
#include "vk/frames.h"

#include <map>
#include <tuple>

namespace bubble {

namespace vk {
class Context;
}

class GpuFluidSolver : public FluidSolver {
public:
    GpuFluidSolver(vk::Context& context, const FluidGrid& grid, const FluidParams& params);
    ~GpuFluidSolver() override;
    void setState(const FluidState& state) override;
    FluidState state() override;
    StepReport step(const StepInput& input) override;
    void runPass(FluidPass pass, const StepInput& input) override;
    std::pair<double, double> divergenceBeforeAfter() override;

    // New physical parameters (viscosity, gravity, drainage, ...) from the next step on; the
    // grid's resolution stays.
    void setParams(const FluidParams& params) { params_ = params; }
    // Records one step into `cmd` (a frame's); the result is in currentState(). The pressure
    // solve records max_cycles V-cycles (-1: the parameters' cap); the GPU skips those it does
    // not need, but each skipped one still costs its dispatches' overhead, so the viewer asks
    // for fewer (the next frame's solve goes on from where this one stopped).
    void recordStep(VkCommandBuffer cmd, const StepInput& input, int max_cycles = -1);
    static constexpr int kInteractiveCycles = 4; // what the viewer records per frame
    const vk::Buffer& currentState() const { return state_[current_]; }
    // GPU time of the last step() (timestamps), milliseconds.
    double lastStepMilliseconds() const { return last_ms_; }
    double time() const { return time_; }
    size_t gpuBytes() const;

private:
    enum Pipe { kGhosts, kGhostsScalar, kAdvect, kDiffuse, kDivergence, kResidual, kVolume, kFinish,
                kSubtract, kApplyVolume, kMacCormack, kCoarseCycle, kExtrapolate,
                kLevelPasses, // multigrid_level.comp: 3 kinds x 3 parts, levelPipe()
                kPipeCount = kLevelPasses + 9 };
    static Pipe levelPipe(uint32_t kind, uint32_t part) { return Pipe(kLevelPasses + 3 * part + kind); }

    // State buffers in, out, b and c; flip_pressure swaps the two pressure buffers.
    VkDescriptorSet set(int in, int out, int b, int c = -1, bool flip_pressure = false);
    void bind(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet set, const void* push, uint32_t push_size);
    void dispatch(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet set, const gpu::FluidPush& push, glm::uvec3 groups);
    void dispatch(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet set, const void* push, uint32_t push_size,
                  glm::uvec3 groups);
    void dispatchIndirect(VkCommandBuffer cmd, Pipe pipe, VkDescriptorSet set, const void* push, uint32_t push_size,
                          VkDeviceSize offset);
    std::vector<float> levelZeroPressure();
    void barrier(VkCommandBuffer cmd);
    void recordHostReads(VkCommandBuffer cmd); // shader writes made visible to the host
    glm::uvec3 interiorGroups() const; // a pass over the interior cells, 8 x 8 tiles per patch
    uint32_t partialCount() const;      // the workgroups of such a pass
    int spare(std::initializer_list<int> used) const;

    void recordGhosts(VkCommandBuffer cmd, int buffer, const gpu::FluidPush& push);
    void recordAdvect(VkCommandBuffer cmd, const gpu::FluidPush& push); // and the forces
    void recordDiffuse(VkCommandBuffer cmd, const gpu::FluidPush& push, const std::vector<float>& weights);
    void recordBeforeProjection(VkCommandBuffer cmd, const PassCoefficients& c);
    void recordAfterProjection(VkCommandBuffer cmd, const PassCoefficients& c);
    // The projection: its start (first guess, right-hand side, armed V-cycles), V-cycles, and
    // its end (the gradient subtracted; with it the drainage and the film volume's sum).
    void recordProjectStart(VkCommandBuffer cmd, const gpu::FluidPush& push);
    // armed: the caller knows these cycles run (step() checks before each), so the passes need
    // not be gated by the GPU's convergence check.
    void recordCycles(VkCommandBuffer cmd, const gpu::FluidPush& push, int cycles, bool armed);
    void recordProjectEnd(VkCommandBuffer cmd, const gpu::FluidPush& push, float drain_kappa);
    void recordProject(VkCommandBuffer cmd, const gpu::FluidPush& push, float drain_kappa, int cycles);
    // volume_summed: the projection's last pass has summed the film volume already.
    void recordVolume(VkCommandBuffer cmd, const gpu::FluidPush& push, bool volume_summed);
    PassCoefficients coefficientsFor(const StepInput& input) const;

    vk::Context& context_;
    const FluidGrid& grid_;
    FluidParams params_;
    double volume_target_ = 0; // host copy, for the buoyancy reference
    uint64_t steps_ = 0;
    double time_ = 0;

    static constexpr int kStateBuffers = 5;
    vk::Buffer state_[kStateBuffers];
    int coarse_cycle_level_ = 1; // the V-cycle's passes from this level down run in one workgroup
    int current_ = 0;
    bool current_ghosts_filled_ = false; // state_[current_]'s ghost cells are up to date
    void setCurrent(int buffer);         // a pass's result becomes the state, its ghosts stale
    int before_projection_ = -1; // the last projection's input, for divergenceBeforeAfter()
    // pressure_, pressure_b_ and rhs_ hold every multigrid level.
    vk::Buffer pressure_, pressure_b_, pressure_previous_, rhs_, cell_pos_, cell_inv_, cell_pu_, cell_pv_, face_u_, face_v_, coef_, edges_,
        ghosts_, sources_, partials_, control_;
    vk::BufferView state_views_[kStateBuffers], pressure_view_, pressure_b_view_, rhs_view_;
    static constexpr size_t kGridViews = 10; // cell_pos_ .. coef_, edges_, ghosts_, sources_: binding order
    vk::BufferView grid_views_[kGridViews];
    vk::DescriptorSetLayout set_layout_;
    vk::PipelineLayout layout_;
    vk::Pipeline pipelines_[kPipeCount];
    vk::DescriptorPool pool_;
    std::map<std::tuple<int, int, int, int, bool>, VkDescriptorSet> sets_;
    vk::GpuTimer timer_;
    double last_ms_ = 0;
};

} // namespace bubble
