#version 450
#extension GL_GOOGLE_include_directive : require
// Film volume and surfactant per workgroup (when the projection's last pass has not summed them).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    reduceFilmTotals(i >= 0 ? cellTotals(loadState(i), i) : vec2(0.0));
}
