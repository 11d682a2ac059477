// What the flow's kernels read and write, declared once: fluid_kernels.h, laplacian.h and
// multigrid_kernels.h call these and nothing else of their includer. The GLSL passes define
// them over their bindings (fluid/bindings.h), the C++ reference over its arrays
// (cpu_solver.cpp, where the kernels are members of one struct and these its member functions).
// Indices are cells of the concatenated arrays (fluid.h).
#ifndef BUBBLE_COMMON_FLUID_ACCESS_H
#define BUBBLE_COMMON_FLUID_ACCESS_H

vec4 loadState(int i);  // the state the pass works on
vec4 loadStateB(int i); // a second state (MacCormack's forward step, diffusion's right-hand side)
vec4 loadStateC(int i); // a third (MacCormack's step back, diffusion's iterate two sweeps back)
float loadPressure(int i);  // the pressure, finest level
float loadIterate(int i);   // the multigrid's iterate, any level (the pressure outside the multigrid)
float loadRhs(int i);       // the multigrid's right-hand side, any level
void storeRhs(int i, float value); // a restriction's right-hand side of a coarser level
vec4 loadCellPosition(int i);      // world position (xyz), sqrt g (w)
uint loadCellFilm(int i);          // the film (FluidParams::films) of interior cell i
vec4 loadCellInverseMetric(int i); // g^11, g^12, g^22, height against gravity
vec4 loadCellTangentU(int i);      // dP/du (xyz)
vec4 loadCellTangentV(int i);      // dP/dv (xyz)
vec4 loadFaceU(int i); // left face of cell i: sqrt g g^11, sqrt g, drain coefficient, a n l
vec4 loadFaceV(int i); // bottom face, the same with g^22
vec4 loadStencil(int i); // a11 of the left face, a22 of the bottom face, a12 of the bottom-left corner, 1 / A_ii
vec4 loadOperator(int i); // the multigrid's operator, any level: a11, a22, a12 as the stencil, diagonal term (fluid.h)
vec4 loadCellCoefficients(int i); // the film's Marangoni coefficient and compressibility, any level (film_kernels.h)
uvec4 loadPatchEdges(int patch_id); // per edge: neighbour + 1 (0: boundary) in bits 0..19, transform in 20..31
AirWave loadAirWave(uint k); // the ambient air flow's waves (SolverControl)
uint passMode(FluidPush pc); // pc.mode, or the pipeline's own constant for it (fluid/bindings.h)
uint splatCount(FluidPush pc); // pc.splat_count, or 0 in a pipeline made for steps without stirring (fluid/bindings.h)
GhostEntry loadGhostEntry(uint k);
uint loadAggregateWord(uint k);              // the aggregate levels' tables (fluid.h's kAggregate*)
void storeAggregateWord(uint k, uint value); // their operators' entries
GhostSource loadGhostSource(uint k);

#endif // BUBBLE_COMMON_FLUID_ACCESS_H
