// Buffers of every fluid pass (one descriptor set layout for all of them) and the accessors
// common/fluid_kernels.h reads through. The multigrid passes define BUBBLE_MULTIGRID first:
// their push constants differ, and they get common/multigrid_kernels.h.
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "common/fluid.h"

layout(local_size_x = BUBBLE_FLUID_TILE, local_size_y = BUBBLE_FLUID_TILE) in;

// What passes write, or update in place: storage buffers.
layout(set = 0, binding = 0) buffer StateIn { vec4 state_in[]; };
layout(set = 0, binding = 1) writeonly buffer StateOut { vec4 state_out[]; };
layout(set = 0, binding = 2) buffer Pressure { float pressure[]; };
layout(set = 0, binding = 3) buffer Rhs { float rhs[]; };
layout(set = 0, binding = 4) buffer PressureOut { float pressure_out[]; };
layout(set = 0, binding = 5) buffer PressurePrevious { float pressure_previous[]; };
layout(set = 0, binding = 6) buffer Partials { float partials[]; };
layout(set = 0, binding = 7) buffer Control { SolverControl control; };
// What stencils read: uniform texel buffers (the state and pressure ones view the storage
// buffers above). lavapipe fetches a texel for all lanes of an invocation group at once,
// where a storage-buffer load runs lane by lane: about 2-3x less time per stencil pass. A
// pass may read cells through these and write others through the storage bindings, never
// the same cells.
layout(set = 0, binding = 8) uniform samplerBuffer t_state_in;
layout(set = 0, binding = 9) uniform samplerBuffer t_state_b;
layout(set = 0, binding = 10) uniform samplerBuffer t_state_c;
layout(set = 0, binding = 11) uniform samplerBuffer t_pressure;
layout(set = 0, binding = 12) uniform samplerBuffer t_rhs;
layout(set = 0, binding = 13) uniform samplerBuffer t_cell_pos;
layout(set = 0, binding = 14) uniform samplerBuffer t_cell_inv;
layout(set = 0, binding = 15) uniform samplerBuffer t_cell_pu;
layout(set = 0, binding = 16) uniform samplerBuffer t_cell_pv;
layout(set = 0, binding = 17) uniform samplerBuffer t_face_u;
layout(set = 0, binding = 18) uniform samplerBuffer t_face_v;
layout(set = 0, binding = 19) uniform samplerBuffer t_coef;
layout(set = 0, binding = 20) uniform usamplerBuffer t_edges;
layout(set = 0, binding = 21) uniform usamplerBuffer t_ghosts;
layout(set = 0, binding = 22) uniform usamplerBuffer t_sources;

#ifdef BUBBLE_MULTIGRID
layout(push_constant) uniform Push { MultigridPush mg; };
#ifdef BUBBLE_MULTIGRID_IN_ONE_WORKGROUP
// Passes follow each other within the dispatch, alternating between the two pressure buffers
// and writing right-hand sides, so they read what they wrote through the storage bindings.
bool mg_flip = false;
#define FIELD(i) (mg_flip ? pressure_out[i] : pressure[i])
#define RHS(i) rhs[i]
#endif
#define WRITE_RHS(i, value) rhs[i] = (value)
#else
layout(push_constant) uniform Push { FluidPush pc; };
#endif

#define STATE(i) texelFetch(t_state_in, int(i))
#define STATE_B(i) texelFetch(t_state_b, int(i))
#define STATE_C(i) texelFetch(t_state_c, int(i))
#define PRESSURE(i) texelFetch(t_pressure, int(i)).x
#ifndef RHS
#define RHS(i) texelFetch(t_rhs, int(i)).x
#endif
#define CELL_POS(i) texelFetch(t_cell_pos, int(i))
#define CELL_INV(i) texelFetch(t_cell_inv, int(i))
#define CELL_PU(i) texelFetch(t_cell_pu, int(i))
#define CELL_PV(i) texelFetch(t_cell_pv, int(i))
#define FACE_U(i) texelFetch(t_face_u, int(i))
#define FACE_V(i) texelFetch(t_face_v, int(i))
#define COEF(i) texelFetch(t_coef, int(i))
#define EDGES(p) texelFetch(t_edges, int(p))
#define GHOST_ENTRY(k) ghostEntry(texelFetch(t_ghosts, int(k)))
#define GHOST_SOURCE(k) ghostSource(texelFetch(t_sources, int(k)).xy)
#ifndef FIELD_T // the pressure, unless the pass names another field
#define FIELD_T float
#define FIELD_B(i) RHS(i)
#endif
#ifndef FIELD
#define FIELD(i) PRESSURE(i)
#endif
GhostEntry ghostEntry(uvec4 e) { return GhostEntry(e.x, e.y, e.z, e.w); }
GhostSource ghostSource(uvec2 s) { return GhostSource(s.x, s.y); }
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
// group]: within each subgroup first (no barrier), then over the subgroups' sums.
shared vec2 bubble_reduce[BUBBLE_FLUID_WORKGROUP];
void reduceToPartials(vec2 value) {
    vec2 sum = subgroupAdd(value);
    if (subgroupElect()) bubble_reduce[gl_SubgroupID] = sum;
    barrier();
    if (gl_LocalInvocationIndex != 0u) return;
    sum = vec2(0.0);
    for (uint k = 0u; k < gl_NumSubgroups; ++k) sum += bubble_reduce[k];
    uint groups = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z;
    uint group = gl_WorkGroupID.x + gl_NumWorkGroups.x * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z);
    partials[group] = sum.x;
    partials[groups + group] = sum.y;
}

#ifndef BUBBLE_MULTIGRID
// The mean thickness now, where the push has h_reference (0: no buoyancy, the seed-faithful
// mode). The host sets the push from the volume target it knows, which lags behind
// evaporation when steps are recorded ahead of their results (the viewer); the GPU's own
// target does not.
float currentMeanThickness() {
    return pc.h_reference > 0.0 ? control.volume_target / control.film_area : 0.0;
}

// The push as addForces wants it: with the current mean thickness as buoyancy reference.
FluidPush forcesPush() {
    FluidPush p = pc;
    p.h_reference = currentMeanThickness();
    return p;
}

// Film volume in cell i: h sqrt(g) / N^2 (the cell's area).
float cellVolume(vec4 state, int i) { return state.z * CELL_POS(i).w / float(pc.n * pc.n); }
#endif
