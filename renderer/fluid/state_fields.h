#pragma once
// The flow's state fields: one row each, and everything else follows from the table: where the
// field lies in the state's vec4 planes (fluid.h), how the passes treat it (the per-plane
// coefficients both solvers use), its name and unit in checkpoints. Adding a scalar field is a
// row here plus the kernels of its own physics; advection, ghost cells, diffusion, the volume
// correction, checkpoints and the GPU-against-CPU tests carry it as they carry the others.
#include "common/fluid.h"
#include "fluid/fluid_params.h"

#include <array>
#include <cstdint>

namespace bubble {

enum class FieldDiffusion { None, Viscosity, ThicknessDiffusion };
// How a field's total is kept (the step's last pass scales it): not, with the film's volume
// (thickness, or what is carried in proportion to it), or to its own total (the surfactant:
// evaporation takes water, not surfactant, and Stam's drainage moves thickness alone).
enum class FieldTotal { Free, Volume, Surfactant };

struct StateField {
    const char* name;
    const char* unit;
    uint32_t component; // of the state, plane-major: plane component / 4, lane component % 4
    uint32_t count;     // components (2: the velocity)
    FieldDiffusion diffusion;
    FieldTotal total;
};

// Plane 0 is fixed: the kernels give velocity (components 0-1) and thickness (2) their physics.
inline constexpr StateField kStateFields[] = {
    {"velocity", "1/s (patch parameter per second)", 0, 2, FieldDiffusion::Viscosity, FieldTotal::Free},
    {"thickness", "nm", 2, 1, FieldDiffusion::ThicknessDiffusion, FieldTotal::Volume},
    // Surface concentration of surfactant on each face, carried with the film: advected and
    // smoothed as thickness is, compressed with it by the film's solve (film_kernels.h), so where
    // only those act G / h keeps its initial value.
    {"surfactant", "mol/m^2", 3, 1, FieldDiffusion::ThicknessDiffusion, FieldTotal::Surfactant},
};

constexpr uint32_t stateComponentCount() {
    uint32_t end = 0;
    for (const StateField& f : kStateFields) end = end > f.component + f.count ? end : f.component + f.count;
    return end;
}
// A row past the last plane's fourth component takes another plane: raise BUBBLE_STATE_PLANES
// (the kernels loop over the planes; every pass carries the new one).
static_assert((stateComponentCount() + 3) / 4 == BUBBLE_STATE_PLANES, "fluid.h's plane count must hold the field table");
static_assert(kStateFields[0].component == 0 && kStateFields[0].count == 2 && kStateFields[1].component == 2 &&
                  kStateFields[2].component == 3,
              "the kernels take velocity, thickness and surfactant from plane 0");

// Where a field's first component lies.
struct StateSlot {
    uint32_t plane, lane;
};
constexpr StateSlot stateSlot(const StateField& field) { return {field.component / 4, field.component % 4}; }
const StateField& stateField(const char* name);

// The per-plane coefficients of a step with these parameters (fluid.h).
std::array<gpu::StatePlaneCoefficients, BUBBLE_STATE_PLANES> statePlaneCoefficients(const FluidParams& params);

} // namespace bubble
