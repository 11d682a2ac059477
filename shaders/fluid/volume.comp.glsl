#version 450
#extension GL_GOOGLE_include_directive : require
// Film volume per workgroup (when no drainage pass has summed it).
#include "bindings.h"
void main() {
    float volume = 0.0;
    for (uint r = 0u; r < BUBBLE_FLUID_STRIP; ++r) {
        int i = interiorIndex(r);
        if (i >= 0) volume += cellVolume(state_in[i], i);
    }
    reduceToPartials(vec2(volume, 0.0));
}
