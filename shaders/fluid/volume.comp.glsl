#version 450
#extension GL_GOOGLE_include_directive : require
// Film volume per workgroup: sum of h sqrt(g) / N^2 (cell areas).
#include "bindings.h"
void main() {
    int i = interiorIndex();
    float v = 0.0;
    if (i >= 0) v = state_in[i].z * cell_pos[i].w / float(pc.n * pc.n);
    reduceToPartials(v);
}
