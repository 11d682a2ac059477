#version 450
#extension GL_GOOGLE_include_directive : require
// |b - A p|^2 per workgroup.
#include "bindings.h"
void main() {
    int i = interiorIndex();
    float r = 0.0;
    if (i >= 0) r = multigridResidual(pc.n, i);
    reduceToPartials(vec2(r * r, 0.0));
}
