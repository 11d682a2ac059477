#version 450
#extension GL_GOOGLE_include_directive : require
// Conservative gravity drainage of thickness (flux ~ h^3), coefficient = kappa; sums the film
// volume after it per workgroup, for the volume correction.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    float volume = 0.0;
    if (i >= 0) {
        ivec3 c = interiorCoords();
        vec4 drained = drain(pc.n, pc.dt, pc.coefficient, c.x, c.y, c.z);
        state_out[i] = drained;
        volume = cellVolume(drained, i);
    }
    reduceToPartials(vec2(volume, 0.0));
}
