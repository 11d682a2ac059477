#version 450
#extension GL_GOOGLE_include_directive : require
// One pass over an aggregate level (fluid.h's kAggregate*), an invocation a row, 64 to a
// workgroup, pressure -> pressure_out: a pipeline per kind, a damped Jacobi sweep (a Chebyshev
// one where mg.weight > 0, blending with the iterate two sweeps back, which the buffer it writes
// still holds) or the restriction from the patches' coarsest level; or, an invocation an
// entry, the level's Galerkin operator from that level's: A P first, then P^T (A P).
// mg: the level's push (step_plan.h's multigridPush: n 0, its rows as `patches`, its number
// among the aggregate levels as `ghost_first`).
#define BUBBLE_MULTIGRID
#include "bindings.h"

layout(constant_id = 0) const uint kPassKind = kMultigridSmooth;
void main() {
    uint k = flatInvocation(), a = mg.ghost_first;
    if (kPassKind == kMultigridGalerkin || kPassKind == kMultigridGalerkinProduct) {
        if (k < aggregateGalerkinEntries(kPassKind, a)) storeAggregateGalerkinEntry(kPassKind, a, k);
        return;
    }
    if (k >= mg.patches) return;
    int target = int(mg.base + k);
    float value = aggregateRowValue(kPassKind, mg, a, k);
    if (mg.weight > 0.0) {
        float older = (mg.stage_flags & kStageOlderIsZero) != 0u ? 0.0 : pressure_out[target];
        value = chebyshevStep(mg.weight, value, older);
    }
    pressure_out[target] = value;
}
