#version 450
#extension GL_GOOGLE_include_directive : require
// Film volume per workgroup (when no drainage pass has summed it).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    reduceToPartials(vec2(i >= 0 ? cellVolume(loadState(i), i) : 0.0, 0.0));
}
