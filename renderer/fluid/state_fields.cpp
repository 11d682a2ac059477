#include "fluid/state_fields.h"

#include "fluid/step_plan.h"

#include <cstring>
#include <stdexcept>
#include <string>

namespace bubble {

const StateField& stateField(const char* name) {
    for (const StateField& f : kStateFields)
        if (std::strcmp(f.name, name) == 0) return f;
    throw std::logic_error(std::string("no state field named ") + name);
}

std::array<gpu::StatePlaneCoefficients, BUBBLE_STATE_PLANES> statePlaneCoefficients(const FluidParams& params) {
    std::array<gpu::StatePlaneCoefficients, BUBBLE_STATE_PLANES> planes{};
    for (const StateField& f : kStateFields)
        for (uint32_t c = f.component; c < f.component + f.count; ++c) {
            const double kappa = f.diffusion == FieldDiffusion::Viscosity            ? sceneViscosity(params)
                                 : f.diffusion == FieldDiffusion::ThicknessDiffusion ? sceneThicknessDiffusion(params)
                                                                                      : 0.0;
            planes[c / 4].kappa_dt[int(c % 4)] = float(kappa * params.dt);
            planes[c / 4].correction[int(c % 4)] = float(int(f.total));
        }
    return planes;
}

} // namespace bubble
