#version 450
#extension GL_GOOGLE_include_directive : require
// The corrections that keep the film's volume and its surfactant (fluid/state_fields.h says which
// field takes which), then evaporation of thickness (each film's rate, nm/s), never negative. Mode 1
// (with evaporation) also sums each film's new volume and surfactant per workgroup, as the
// volume pass would after it. A column of cells an invocation (columns.h): a quarter of the
// workgroups, whose sums' barriers cost CPU drivers more than the corrections do; the rows are
// loaded first and stored after, since loads that follow a store are not shared.
#include "bindings.h"
#include "columns.h"
void main() {
    Column column = interiorColumn(pc.n, 0u);
    int stride = fluidStride(pc.n);
    FilmTotals film = control.films[filmOfPatch(gl_GlobalInvocationID.z)];
    vec2 totals = vec2(0.0);
    [[unroll]] for (uint k = 0u; k < BUBBLE_STATE_PLANES; ++k) {
        int offset = statePlaneOffset(pc.n, pc.patches, k);
        vec4 factor = correctionFactor(constants.planes[k].correction, film.scale, film.surfactant_scale);
        vec4 corrected[BUBBLE_FLUID_ROWS];
        [[unroll]] for (int r = 0; r < kColumnRows; ++r) corrected[r] = loadState(columnCell(column, r, stride) + offset) * factor;
        [[unroll]] for (int r = 0; r < kColumnRows; ++r)
            if (r < column.rows) {
                int i = columnCell(column, r, stride);
                vec4 s = corrected[r];
                if (k == 0u) {
                    s.z = max(s.z - film.evaporation * pc.dt, 0.0);
                    totals += cellTotals(s, i);
                }
                state_in[i + offset] = s;
            }
    }
    if (passMode(pc) == 1u) reduceFilmTotals(totals);
}
