#version 450
#extension GL_GOOGLE_include_directive : require
// The corrections that keep the film's volume and its surfactant (fluid/state_fields.h says which
// field takes which), then evaporation of thickness (each film's rate, nm/s), never negative. Mode 1
// (with evaporation) also sums each film's new volume and surfactant per workgroup, as the
// volume pass would after it.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    vec2 totals = vec2(0.0);
    if (i >= 0) {
        FilmTotals film = control.films[filmOfPatch(gl_GlobalInvocationID.z)];
        for (uint k = 0u; k < BUBBLE_STATE_PLANES; ++k) {
            int j = i + statePlaneOffset(pc.n, pc.patches, k);
            // Read through the texel view (lavapipe fetches it for all lanes at once), then written.
            vec4 s = loadState(j) * correctionFactor(constants.planes[k].correction, film.scale, film.surfactant_scale);
            if (k == 0u) {
                s.z = max(s.z - film.evaporation * pc.dt, 0.0);
                totals = cellTotals(s, i);
            }
            state_in[j] = s;
        }
    }
    if (passMode(pc) == 1u) reduceFilmTotals(totals);
}
