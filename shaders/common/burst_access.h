// What the burst's kernels read, declared once (as fluid_access.h for the flow): the GLSL
// passes define these over their bindings (burst/bindings.h), the C++ reference over its
// arrays (burst/cpu_burst.cpp).
#ifndef BUBBLE_COMMON_BURST_ACCESS_H
#define BUBBLE_COMMON_BURST_ACCESS_H

vec4 loadBurst(int i);          // the burst record the pass reads (burst.h)
vec4 loadFilm(int i);           // the flow's state, plane 0: u^1, u^2, h (nm), G (mol/m^2)
vec4 loadCellPosition(int i);   // world position (xyz), sqrt g (w)
vec4 loadCellNormal(int i);     // the surface's unit normal (xyz)
uvec4 loadPatchEdges(int patch_id); // per edge: neighbour + 1 (0: boundary), transform
GhostEntry loadGhostEntry(uint k);
GhostSource loadGhostSource(uint k);

#endif // BUBBLE_COMMON_BURST_ACCESS_H
