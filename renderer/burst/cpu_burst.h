#pragma once
// The burst's CPU reference: the shared kernels over host arrays, one thread.
#include "burst/burst_engine.h"

#include <memory>

namespace bubble {

class CpuBurstEngine : public BurstEngine {
public:
    // `film`: the flow's state cells (plane 0 first), read at every pass; it must outlive this.
    CpuBurstEngine(const FluidGrid& grid, const std::vector<glm::vec4>& film);
    ~CpuBurstEngine() override;
    void reset() override;
    uint32_t seed(const gpu::BurstPush& push) override;
    void subStep(const gpu::BurstPush& push) override;
    uint32_t swept() override { return swept_; }
    std::vector<glm::vec4> record() override { return record_; }
    void geometryChanged() override;
    // What burst_draw.comp writes: the drawn state of every cell, then every cell's droplet.
    std::vector<glm::vec4> drawn(const gpu::BurstPush& push);

    struct Kernels;

private:
    template <typename Pass> void interiorPass(Pass pass);
    void relax(const gpu::BurstPush& push, int passes); // each with its ghosts
    void fillGhosts();

    const FluidGrid& grid_;
    const std::vector<glm::vec4>& film_;
    std::vector<glm::vec4> positions_, normals_, record_, next_;
    std::unique_ptr<Kernels> k_;
    uint32_t swept_ = 0;
};

// The Taylor-Culick speed of `film` (a state cell) as the kernels take it, scene units / s.
double burstRimSpeed(const gpu::BurstPush& push, glm::vec4 film);

} // namespace bubble
