#version 450
#extension GL_GOOGLE_include_directive : require
// The end of the projection (mode 0, Stam's): face fluxes minus the pressure flux, averaged
// back to the cells, and the drainage of thickness (coefficient = kappa; 0: none). Mode 1, the
// film's: its update from the surfactant's change (filmUpdate). The other planes carried over
// unchanged. Sums the film volume and surfactant after it per workgroup.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    vec2 totals = vec2(0.0);
    if (i >= 0) {
        ivec3 c = interiorCoords();
        vec4 updated;
        if (passMode(pc) == 1u) {
            updated = filmUpdate(pc.n, constants.film, c.x, c.y, c.z);
        } else {
            // kappa goes as 1 / h_mean^2 (passCoefficients): from the push's mean to the current one.
            float h_ratio = pc.h_reference > 0.0 ? pc.h_reference / currentMeanThickness() : 1.0;
            updated = projectAndDrain(pc.n, pc.dt, pc.coefficient * h_ratio * h_ratio, c.x, c.y, c.z);
        }
        state_out[i] = updated;
        totals = cellTotals(updated, i);
        for (uint k = 1u; k < BUBBLE_STATE_PLANES; ++k) {
            int offset = statePlaneOffset(pc.n, pc.patches, k);
            state_out[i + offset] = loadState(i + offset);
        }
    }
    reduceToPartials(totals);
}
