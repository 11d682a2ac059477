// Buffers of every fluid pass (one descriptor set layout for all of them) and the accessors
// common/fluid_kernels.h reads through.
#include "common/fluid.h"

layout(local_size_x = BUBBLE_FLUID_WORKGROUP) in;

layout(set = 0, binding = 0) buffer StateIn { vec4 state_in[]; };
layout(set = 0, binding = 1) writeonly buffer StateOut { vec4 state_out[]; };
layout(set = 0, binding = 2) buffer Pressure { float pressure[]; };
layout(set = 0, binding = 3) buffer Rhs { float rhs[]; };
layout(set = 0, binding = 4) readonly buffer CellPos { vec4 cell_pos[]; };
layout(set = 0, binding = 5) readonly buffer CellInv { vec4 cell_inv[]; };
layout(set = 0, binding = 6) readonly buffer CellPu { vec4 cell_pu[]; };
layout(set = 0, binding = 7) readonly buffer CellPv { vec4 cell_pv[]; };
layout(set = 0, binding = 8) readonly buffer FaceU { vec4 face_u[]; };
layout(set = 0, binding = 9) readonly buffer FaceV { vec4 face_v[]; };
layout(set = 0, binding = 10) readonly buffer Corner { float corner[]; };
layout(set = 0, binding = 11) readonly buffer Edges { uvec4 edges[]; };
layout(set = 0, binding = 12) readonly buffer Ghosts { GhostEntry ghosts[]; };
layout(set = 0, binding = 13) readonly buffer Sources { GhostSource sources[]; };
layout(set = 0, binding = 14) buffer Partials { float partials[]; };
layout(set = 0, binding = 15) buffer Control { SolverControl control; };
layout(set = 0, binding = 16) readonly buffer StateB { vec4 state_b[]; };
layout(set = 0, binding = 17) readonly buffer StateC { vec4 state_c[]; };

layout(push_constant) uniform Push { FluidPush pc; };

#define STATE(i) state_in[i]
#define STATE_B(i) state_b[i]
#define STATE_C(i) state_c[i]
#define PRESSURE(i) pressure[i]
#define RHS(i) rhs[i]
#define CELL_POS(i) cell_pos[i]
#define CELL_INV(i) cell_inv[i]
#define CELL_PU(i) cell_pu[i]
#define CELL_PV(i) cell_pv[i]
#define FACE_U(i) face_u[i]
#define FACE_V(i) face_v[i]
#define CORNER(i) corner[i]
#define EDGES(p) edges[p]
#define GHOST_SOURCE(k) sources[k]
#ifndef FIELD
#define FIELD(i) pressure[i]
#define FIELD_B(i) rhs[i]
#define FIELD_T float
#endif
#include "common/fluid_kernels.h"

// Interior cell number k of a dispatch over all interior cells: its index, or -1 past the end.
int interiorIndex(uint k) {
    uint per_patch = pc.n * pc.n;
    if (k >= per_patch * pc.patches) return -1;
    uint pid = k / per_patch, r = k % per_patch;
    return fluidIndex(pc.n, int(pid), int(r % pc.n), int(r / pc.n));
}

// Interior cell number k as (patch, x, y).
ivec3 interiorCoords(uint k) {
    uint per_patch = pc.n * pc.n, r = k % per_patch;
    return ivec3(int(k / per_patch), int(r % pc.n), int(r / pc.n));
}

// Sum of `value` over the workgroup into partials[group] (tree in shared memory).
shared float bubble_reduce[BUBBLE_FLUID_WORKGROUP];
void reduceToPartials(float value) {
    uint t = gl_LocalInvocationID.x;
    bubble_reduce[t] = value;
    barrier();
    for (uint stride = BUBBLE_FLUID_WORKGROUP / 2u; stride > 0u; stride >>= 1u) {
        if (t < stride) bubble_reduce[t] += bubble_reduce[t + stride];
        barrier();
    }
    if (t == 0u) partials[gl_WorkGroupID.x] = bubble_reduce[0];
}
