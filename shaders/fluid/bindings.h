// Buffers of every fluid pass (one descriptor set layout for all of them) and the accessors
// common/fluid_kernels.h reads through. The multigrid passes define BUBBLE_MULTIGRID first:
// their push constants differ, and they get common/multigrid_kernels.h.
#include "common/fluid.h"

layout(local_size_x = BUBBLE_FLUID_TILE, local_size_y = BUBBLE_FLUID_TILE) in;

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
layout(set = 0, binding = 10) readonly buffer Coef { vec4 coef[]; };
layout(set = 0, binding = 11) readonly buffer Edges { uvec4 edges[]; };
layout(set = 0, binding = 12) readonly buffer Ghosts { GhostEntry ghosts[]; };
layout(set = 0, binding = 13) readonly buffer Sources { GhostSource sources[]; };
layout(set = 0, binding = 14) buffer Partials { float partials[]; };
layout(set = 0, binding = 15) buffer Control { SolverControl control; };
layout(set = 0, binding = 16) readonly buffer StateB { vec4 state_b[]; };
layout(set = 0, binding = 17) readonly buffer StateC { vec4 state_c[]; };
layout(set = 0, binding = 18) buffer PressureOut { float pressure_out[]; };
layout(set = 0, binding = 19) buffer PressurePrevious { float pressure_previous[]; };

#ifdef BUBBLE_MULTIGRID
layout(push_constant) uniform Push { MultigridPush mg; };
// The coarsest solve alternates between the two pressure buffers.
bool mg_flip = false;
#define FIELD(i) (mg_flip ? pressure_out[i] : pressure[i])
#define FIELD_B(i) rhs[i]
#define FIELD_T float
#else
layout(push_constant) uniform Push { FluidPush pc; };
#endif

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
#define COEF(i) coef[i]
#define EDGES(p) edges[p]
#define GHOST_ENTRY(k) ghosts[k]
#define GHOST_SOURCE(k) sources[k]
#ifndef FIELD
#define FIELD(i) pressure[i]
#define FIELD_B(i) rhs[i]
#define FIELD_T float
#endif
#include "common/fluid_kernels.h"

// A 1-D dispatch (ghost entries): this invocation's number.
uint flatInvocation() { return gl_WorkGroupID.x * BUBBLE_FLUID_WORKGROUP + gl_LocalInvocationIndex; }

#ifdef BUBBLE_MULTIGRID
#include "common/multigrid_kernels.h"
#else

// A dispatch over the interior cells has invocation (x, y, patch): this one's cell as
// (patch, x, y), and its index (-1 past the patch's edge).
ivec3 interiorCoords() {
    return ivec3(int(gl_GlobalInvocationID.z), int(gl_GlobalInvocationID.x), int(gl_GlobalInvocationID.y));
}

int interiorIndex() {
    if (gl_GlobalInvocationID.x >= pc.n || gl_GlobalInvocationID.y >= pc.n) return -1;
    ivec3 c = interiorCoords();
    return fluidIndex(pc.n, c.x, c.y, c.z);
}
#endif

// Sums of the two values over the workgroup into partials[group] and partials[groups +
// group] (tree in shared memory).
shared vec2 bubble_reduce[BUBBLE_FLUID_WORKGROUP];
void reduceToPartials(vec2 value) {
    uint t = gl_LocalInvocationIndex;
    bubble_reduce[t] = value;
    barrier();
    for (uint stride = BUBBLE_FLUID_WORKGROUP / 2u; stride > 0u; stride >>= 1u) {
        if (t < stride) bubble_reduce[t] += bubble_reduce[t + stride];
        barrier();
    }
    uint groups = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z;
    uint group = gl_WorkGroupID.x + gl_NumWorkGroups.x * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z);
    if (t == 0u) {
        partials[group] = bubble_reduce[0].x;
        partials[groups + group] = bubble_reduce[0].y;
    }
}

#ifndef BUBBLE_MULTIGRID
// Film volume in cell i: h sqrt(g) / N^2 (the cell's area).
float cellVolume(vec4 state, int i) { return state.z * cell_pos[i].w / float(pc.n * pc.n); }
#endif
