#version 450
#extension GL_GOOGLE_include_directive : require
// One workgroup sums the partials and acts on the totals (mode): 0 stores |b|^2 and arms the
// pressure's V-cycles unless the first guess meets the tolerance; 1 counts a V-cycle, checks
// the residual and stops the cycles once it is below tolerance or at the cap (both open the
// projection's end's gated dispatches once the cycles stop, and close them while they go on;
// a cycle that finds the film operator's coarser levels stale opens their rebuilding, once);
// 2 sets the volume's and the surfactant's correction factors; 3 sets the volume target (after
// evaporation).
#include "bindings.h"

void armPressureCycles(bool done) {
    for (uint l = 0u; l < control.levels; ++l)
        for (uint part = 0u; part < 3u; ++part) {
            uint k = levelArgsIndex(part, l);
            control.level_args[k] = done ? 0u : control.level_groups[k / 3u];
        }
    control.single_args[0] = done ? 0u : 1u;
    for (uint k = 0u; k < uint(BUBBLE_END_DISPATCHES); ++k) control.end_args[3u * k] = done ? control.end_groups[k] : 0u;
}

void main() {
    uint t = gl_LocalInvocationIndex;
    vec2 sum = vec2(0.0);
    uint count = pc.patches; // here: how many partials
    for (uint k = t; k < count; k += BUBBLE_FLUID_WORKGROUP) sum += vec2(partials[k], partials[count + k]);
    bubble_reduce[t] = sum;
    barrier();
    for (uint stride = BUBBLE_FLUID_WORKGROUP / 2u; stride > 0u; stride >>= 1u) {
        if (t < stride) bubble_reduce[t] += bubble_reduce[t + stride];
        barrier();
    }
    if (t != 0u) return;
    float total = bubble_reduce[0].x;
    if (pc.mode == 0u || pc.mode == 1u) {
        if (pc.mode == 0u) {
            control.rhs_norm2 = total;
            control.iterations = 0u;
            total = bubble_reduce[0].y; // the first guess's residual
            // coefficient 1: the film's coarser levels are this step's own, nothing to rebuild
            control.film_rebuilt = pc.coefficient > 0.0 ? kFilmLevelsCurrent : 0u;
        } else {
            control.iterations += 1u;
        }
        float before = control.residual;
        control.residual = control.rhs_norm2 > 0.0 ? sqrt(total / control.rhs_norm2) : 0.0;
        bool done = !(control.rhs_norm2 > 0.0) || control.residual <= control.tolerance ||
                    control.iterations >= control.max_iterations;
        armPressureCycles(done);
        bool stale = pc.mode == 1u && !done && control.film_rebuilt == 0u && rebuildsCoarseFilmLevels(before, control.residual, control.iterations);
        if (stale) control.film_rebuilt = control.iterations;
        for (uint k = 0u; k < 2u * control.levels; ++k) control.film_args[3u * k] = stale ? control.film_groups[k] : 0u;
    } else if (pc.mode == 2u) {
        control.volume = total;
        control.scale = total > 0.0 ? control.volume_target / total : 1.0;
        float surfactant = bubble_reduce[0].y;
        control.surfactant = surfactant;
        control.surfactant_scale = surfactant > 0.0 ? control.surfactant_target / surfactant : 1.0;
    } else {
        control.volume_target = total;
    }
}
