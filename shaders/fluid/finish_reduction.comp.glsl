#version 450
#extension GL_GOOGLE_include_directive : require
// One workgroup sums the partials and acts on the totals (mode): 0 stores |b|^2 and arms the
// pressure's V-cycles unless the first guess meets the tolerance; 1 counts a V-cycle, checks
// the residual and stops the cycles once it is below tolerance or at the cap (both open the
// projection's end's gated dispatches once the cycles stop, and close them while they go on;
// a cycle that finds the film operator's coarser levels stale opens their rebuilding, once);
// 2 sets each film's volume and surfactant correction factors; 3 sets each film's volume target
// (after evaporation).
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

// The sums of partials[first, first + count) and partials[first + count, first + 2 count).
vec2 sumPartials(uint first, uint count) {
    uint t = gl_LocalInvocationIndex;
    vec2 sum = vec2(0.0);
    for (uint k = t; k < count; k += BUBBLE_FLUID_WORKGROUP) sum += vec2(partials[first + k], partials[first + count + k]);
    barrier(); // an earlier call's total is read
    bubble_reduce[t] = sum;
    barrier();
    for (uint stride = BUBBLE_FLUID_WORKGROUP / 2u; stride > 0u; stride >>= 1u) {
        if (t < stride) bubble_reduce[t] += bubble_reduce[t + stride];
        barrier();
    }
    return bubble_reduce[0];
}

void main() {
    uint t = gl_LocalInvocationIndex;
    uint count = pc.patches; // here: how many partials (a film's, in modes 2 and 3)
    if (pc.mode >= 2u) {
        // Each film's totals (reduceFilmTotals): its own corrections, its own target.
        for (uint f = 0u; f < control.film_count; ++f) {
            vec2 totals = sumPartials(2u * f * count, count);
            if (t == 0u && pc.mode == 2u) {
                control.films[f].volume = totals.x;
                control.films[f].scale = totals.x > 0.0 ? control.films[f].volume_target / totals.x : 1.0;
                control.films[f].surfactant = totals.y;
                control.films[f].surfactant_scale = totals.y > 0.0 ? control.films[f].surfactant_target / totals.y : 1.0;
            } else if (t == 0u) {
                control.films[f].volume_target = totals.x;
            }
        }
        return;
    }
    vec2 sums = sumPartials(0u, count);
    if (t != 0u) return;
    float total = sums.x;
    if (pc.mode == 0u) {
        control.rhs_norm2 = total;
        control.iterations = 0u;
        total = sums.y; // the first guess's residual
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
}
