#version 450
#extension GL_GOOGLE_include_directive : require
// The pressure solve's first guess, cell by cell over the finest level (ghosts included, being
// copies): p <- 2 p - p_previous, p_previous <- p.
#include "bindings.h"
void main() {
    uint i = flatInvocation();
    if (i >= pc.mode) return; // mode: cells of the finest level
    float p = pressure[i];
    pressure[i] = extrapolatedPressure(p, pressure_previous[i]);
    pressure_previous[i] = p;
}
