#pragma once
// The surface flow on the GPU: the step's schedule of passes (fluid_kernels.h) recorded as
// compute dispatches, the pressure solve's convergence decided on the GPU (indirect dispatch),
// exact barriers after every dispatch, GPU timestamps per step, and the state's upload and
// download. Buffers and descriptor sets: gpu_fluid_resources.h; pipelines: fluid_pipelines.h.
#include "fluid/fluid_pipelines.h"
#include "fluid/fluid_solver.h"
#include "fluid/gpu_fluid_resources.h"
#include "fluid/multigrid_schedule.h"
#include "vk/frames.h"

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace bubble {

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
    // Back to Stam's model: the grid's own operator is uploaded again (no step may be in flight).
    void setParams(const FluidParams& params);
    // The grid's arrays go to the same buffers (every set stays valid).
    void geometryChanged() override;
    // Records one step into `cmd` (a frame's); the result is in currentState(). The pressure
    // solve records max_cycles V-cycles (-1: the parameters' cap); the GPU skips those it does
    // not need, but each skipped one still costs its dispatches' overhead, so the viewer asks
    // for fewer (the next frame's solve goes on from where this one stopped).
    void recordStep(VkCommandBuffer cmd, const StepInput& input, int max_cycles = -1);
    static constexpr int kInteractiveCycles = 4; // what the viewer records per frame
    // Copies the current state's plane 0 into `dst` for drawing (the viewer's own buffer per frame in
    // flight, which later steps never write), made visible to the vertex and fragment stages.
    void recordCopyForDrawing(VkCommandBuffer cmd, const vk::Buffer& dst);
    const vk::Buffer& currentState() const { return resources_.state[current_]; }
    // GPU time of the last step() (timestamps), milliseconds.
    double lastStepMilliseconds() const { return last_ms_; }
    double time() const { return time_; }
    size_t gpuBytes() const { return resources_.bytes(); }
    // The most V-cycles step() records in its first submission (one more than the last step
    // needed; the GPU skips those not needed).
    static constexpr int kMaxCyclesPerSubmission = 8;

    // GPU time per pass of step(), for finding where a step's time goes: with profiling on,
    // every dispatch is followed by a timestamp, which costs time of its own, so the step's own
    // figure is for runs without it.
    struct PassTime {
        std::string pass; // the kernel's name (fluidKernelName)
        int level;        // the multigrid level of a level or film operator pass, else -1
        double milliseconds; // since profiling was turned on
        uint64_t dispatches;
    };
    void setProfiling(bool on);
    std::vector<PassTime> passTimes() const; // the most time first
    uint64_t profiledSteps() const { return profiled_steps_; }
    static constexpr uint32_t kProfileQueries = 2048; // timestamps a submission may take

private:
    using Binding = GpuFluidResources::Binding;
    void dispatch(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const void* push, uint32_t push_size,
                  glm::uvec3 groups);
    void dispatch(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const gpu::FluidPush& push, glm::uvec3 groups) {
        dispatch(cmd, kernel, binding, &push, sizeof push, groups);
    }
    // Gated by the GPU: the groups come from the control buffer at `offset`.
    void dispatchIndirect(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const void* push,
                          uint32_t push_size, VkDeviceSize offset);
    // A dispatch of one of the projection's end's shapes (gpu::kEnd*); `gated`: only once the
    // V-cycles recorded before it have stopped (SolverControl::end_args).
    void dispatchEnd(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const gpu::FluidPush& push,
                     uint32_t shape, bool gated);
    glm::uvec3 endGroups(uint32_t shape) const;
    void bindKernel(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding, const void* push, uint32_t push_size);
    // What the kernel wrote, made visible to the passes after it (and to indirect dispatch,
    // where it wrote the control buffer).
    void barrierAfter(VkCommandBuffer cmd, FluidKernel kernel, const Binding& binding);
    // The step's results made visible to drawing, copies and the host.
    void recordHandOff(VkCommandBuffer cmd);
    std::vector<float> levelZeroPressure();
    glm::uvec3 interiorGroups() const; // a pass over the interior cells, 8 x 8 tiles per patch
    uint32_t partialCount() const;      // the workgroups of such a pass
    uint32_t columnPartialCount() const; // those of a pass over them in columns (fluid/columns.h)
    uint32_t measuredPartialCount() const; // those of the V-cycle's last pass, which measures the residual
    int spare(std::initializer_list<int> used) const;
    Binding passBinding(int in, int out, int b, int c = -1) const { return {in, out, b, c < 0 ? b : c, false}; }
    Binding onCurrent() const { return passBinding(current_, current_, current_); }

    void recordGhosts(VkCommandBuffer cmd, int buffer, const gpu::FluidPush& push, bool gated = false);
    void recordAdvect(VkCommandBuffer cmd, const gpu::FluidPush& push); // and the forces
    void recordDiffuse(VkCommandBuffer cmd, const PassCoefficients& c);
    // The field table's per-plane coefficients into the control buffer, for the passes after.
    void recordPlaneCoefficients(VkCommandBuffer cmd, const PassCoefficients& c);
    void recordBeforeProjection(VkCommandBuffer cmd, const PassCoefficients& c);
    // gated: the end of a projection whose V-cycles may not have stopped (dispatchEnd).
    void recordAfterProjection(VkCommandBuffer cmd, const PassCoefficients& c, bool gated = false);
    // The projection: its start (first guess, right-hand side, armed V-cycles), V-cycles, and
    // its end (the gradient subtracted; with it the drainage and the film volume's sum).
    void recordProjectStart(VkCommandBuffer cmd, const gpu::FluidPush& push);
    FilmCoarseLevels::Work recordFilmOperator(VkCommandBuffer cmd);
    // The film's restriction (where `restricted`) and operator on `level`; gated: where the V-cycle
    // just done found the coarser levels stale (SolverControl::film_args).
    void recordFilmLevel(VkCommandBuffer cmd, uint32_t level, bool restricted, bool gated);
    glm::uvec3 filmGroups(uint32_t pass, uint32_t level) const; // pass 0: the restriction, 1: the operator
    void recordStage(VkCommandBuffer cmd, const gpu::MultigridStage& stage, bool measured = false);
    // `cycles` V-cycles of the schedule, each gated by the GPU's convergence check.
    void recordCycles(VkCommandBuffer cmd, const gpu::FluidPush& push, int cycles);
    void recordProjectEnd(VkCommandBuffer cmd, const PassCoefficients& c, bool gated = false);
    void recordProject(VkCommandBuffer cmd, const PassCoefficients& c, int cycles);
    // volume_summed: the projection's last pass has summed the film volume already.
    void recordVolume(VkCommandBuffer cmd, const gpu::FluidPush& push, bool volume_summed, bool gated = false);
    PassCoefficients coefficientsFor(const StepInput& input) const;

    vk::Context& context_;
    const FluidGrid& grid_;
    FluidParams params_;
    MultigridSchedule schedule_;
    GpuFluidResources resources_;
    FluidPipelines pipelines_;
    // Host copies of the films' targets (for the buoyancy reference and state()).
    std::vector<double> volume_targets_, surfactant_targets_;
    void setFilmControl(gpu::SolverControl& control) const; // the films' part of the control buffer
    void readFilmTargets(const gpu::SolverControl& control);
    uint64_t steps_ = 0;
    double time_ = 0;
    int last_cycles_ = 1;
    // What the control buffer's per-plane coefficients hold (valid once recorded after setState).
    std::array<gpu::StatePlaneCoefficients, BUBBLE_STATE_PLANES> recorded_planes_{};
    gpu::FilmConstants recorded_film_{};
    std::array<gpu::AirWave, BUBBLE_AIR_WAVES> recorded_air_{};
    bool planes_recorded_ = false;

    FilmCoarseLevels film_coarse_; // the film operator's coarser levels: built, and from what
    int current_ = 0;
    bool current_ghosts_filled_ = false; // state[current_]'s ghost cells are up to date
    void setCurrent(int buffer);         // a pass's result becomes the state, its ghosts stale
    int before_projection_ = -1; // the last projection's input, for divergenceBeforeAfter()
    // Where recording stands, to go back to where a gated end did not run.
    struct RecordingCursor {
        int current, before_projection;
        bool ghosts_filled;
        uint64_t steps;
        double time;
    };
    RecordingCursor cursor() const { return {current_, before_projection_, current_ghosts_filled_, steps_, time_}; }
    void restore(const RecordingCursor& c);
    vk::GpuTimer timer_; // a step's start, its first submission's end, the end of the last where there are more
    double last_ms_ = 0;

    // Profiling (setProfiling): the dispatches of the submission being recorded, each with the
    // timestamp after it; their times added up per (kernel, level) once it has run.
    // Gated dispatches that did nothing are left out: the marks know the V-cycle (its number in
    // the step) or the gated end they belong to, and the step how many cycles ran.
    static constexpr int kUngated = -1, kGatedEnd = -2;
    struct ProfileMark {
        FluidKernel kernel;
        int level, gate;
        bool stale_rebuild; // the film's coarser levels rebuilt before cycle `gate`, if it found them stale
    };
    void beginProfiledSubmission(VkCommandBuffer cmd);
    void markProfile(VkCommandBuffer cmd, FluidKernel kernel, int level);
    void collectProfile(bool end_ran = true);
    std::unique_ptr<vk::GpuTimer> profile_timer_;
    std::vector<ProfileMark> profile_marks_;
    int recording_gate_ = kUngated;
    bool rebuilding_stale_levels_ = false;
    int cycles_recorded_ = 0; // this step's, before the cycles being recorded
    bool profiling_ = false;
    bool profiling_submission_ = false;
    std::map<std::pair<FluidKernel, int>, std::pair<double, uint64_t>> profile_totals_;
    uint64_t profiled_steps_ = 0;
};

} // namespace bubble
