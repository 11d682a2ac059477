// Buffers of every fluid pass (one descriptor set layout for all of them, fluid.h's bindings)
// and the accessors the kernels read through (fluid_access.h). The multigrid passes define
// BUBBLE_MULTIGRID first: their push constants differ.
#ifndef BUBBLE_FLUID_BINDINGS_H
#define BUBBLE_FLUID_BINDINGS_H
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "common/fluid.h"
#include "common/fluid_access.h"

// Rows of a workgroup: specialization constant 2, the device profile's column_tile in column passes.
layout(local_size_x = BUBBLE_FLUID_TILE, local_size_y = BUBBLE_FLUID_TILE, local_size_y_id = 2) in;

// What passes write, or update in place: storage buffers.
layout(set = 0, binding = BUBBLE_BINDING_STATE_IN) buffer StateIn { vec4 state_in[]; };
layout(set = 0, binding = BUBBLE_BINDING_STATE_OUT) writeonly buffer StateOut { vec4 state_out[]; };
// The coarse cycle in one workgroup (multigrid_coarse_cycle.comp) hands the iterates and the
// right-hand sides from invocation to invocation through these: coherent, so that its
// memoryBarrierBuffer() and barrier() make each stage's stores visible to the next stage's loads
// (without it a GPU may keep them in a non-coherent per-CU cache).
#ifdef BUBBLE_MULTIGRID_IN_ONE_WORKGROUP
#define BUBBLE_HANDED_ON coherent
#else
#define BUBBLE_HANDED_ON
#endif
layout(set = 0, binding = BUBBLE_BINDING_PRESSURE) BUBBLE_HANDED_ON buffer Pressure { float pressure[]; };
layout(set = 0, binding = BUBBLE_BINDING_RHS) BUBBLE_HANDED_ON buffer Rhs { float rhs[]; };
layout(set = 0, binding = BUBBLE_BINDING_PRESSURE_OUT) BUBBLE_HANDED_ON buffer PressureOut { float pressure_out[]; };
layout(set = 0, binding = BUBBLE_BINDING_PRESSURE_PREVIOUS) buffer PressurePrevious { float pressure_previous[]; };
layout(set = 0, binding = BUBBLE_BINDING_PARTIALS) buffer Partials { float partials[]; };
layout(set = 0, binding = BUBBLE_BINDING_CONTROL) buffer Control { SolverControl control; };
layout(set = 0, binding = BUBBLE_BINDING_SCHEDULE) readonly buffer Schedule { MultigridStage schedule[]; };
layout(set = 0, binding = BUBBLE_BINDING_OPERATOR) writeonly buffer Operator { vec4 operator_out[]; };
layout(set = 0, binding = BUBBLE_BINDING_CELL_COEFFICIENTS) writeonly buffer CellCoefficients { vec4 cell_coefficients_out[]; };
layout(set = 0, binding = BUBBLE_BINDING_AGGREGATES) buffer Aggregates { uint aggregates[]; };
// What stencils read: uniform texel buffers. CPU drivers such as lavapipe fetch a texel for all
// lanes of an invocation group at once, where a storage-buffer load runs lane by lane. A pass
// may read cells through these and write others through the storage bindings, never the same
// cells.
layout(set = 0, binding = BUBBLE_BINDING_T_STATE_IN) uniform samplerBuffer t_state_in;
layout(set = 0, binding = BUBBLE_BINDING_T_STATE_B) uniform samplerBuffer t_state_b;
layout(set = 0, binding = BUBBLE_BINDING_T_STATE_C) uniform samplerBuffer t_state_c;
layout(set = 0, binding = BUBBLE_BINDING_T_PRESSURE) uniform samplerBuffer t_pressure;
layout(set = 0, binding = BUBBLE_BINDING_T_RHS) uniform samplerBuffer t_rhs;
layout(set = 0, binding = BUBBLE_BINDING_T_OPERATOR) uniform samplerBuffer t_operator;
layout(set = 0, binding = BUBBLE_BINDING_T_CELL_COEFFICIENTS) uniform samplerBuffer t_cell_coefficients;
layout(set = 0, binding = BUBBLE_BINDING_T_CELL_POS) uniform samplerBuffer t_cell_pos;
layout(set = 0, binding = BUBBLE_BINDING_T_CELL_INV) uniform samplerBuffer t_cell_inv;
layout(set = 0, binding = BUBBLE_BINDING_T_CELL_PU) uniform samplerBuffer t_cell_pu;
layout(set = 0, binding = BUBBLE_BINDING_T_CELL_PV) uniform samplerBuffer t_cell_pv;
layout(set = 0, binding = BUBBLE_BINDING_T_FACE_U) uniform samplerBuffer t_face_u;
layout(set = 0, binding = BUBBLE_BINDING_T_FACE_V) uniform samplerBuffer t_face_v;
layout(set = 0, binding = BUBBLE_BINDING_T_COEF) uniform samplerBuffer t_coef;
layout(set = 0, binding = BUBBLE_BINDING_T_EDGES) uniform usamplerBuffer t_edges;
layout(set = 0, binding = BUBBLE_BINDING_T_GHOSTS) uniform usamplerBuffer t_ghosts;
layout(set = 0, binding = BUBBLE_BINDING_T_SOURCES) uniform usamplerBuffer t_sources;
// The same buffers as read-only storage (fluid.h's BUBBLE_BINDING_READS), read where
// kTexelReads is off (the device profile's texel_reads, constant 5): a GPU's plain loads go
// through the same caches without the texel path's format conversion and bounds check.
layout(constant_id = 5) const bool kTexelReads = true;
#define BUBBLE_READS(T, NAME, TEXEL) \
    layout(set = 0, binding = TEXEL + BUBBLE_READS_FROM_TEXELS) readonly buffer NAME##Reads { T NAME[]; };
BUBBLE_READS(vec4, s_state_in, BUBBLE_BINDING_T_STATE_IN)
BUBBLE_READS(vec4, s_state_b, BUBBLE_BINDING_T_STATE_B)
BUBBLE_READS(vec4, s_state_c, BUBBLE_BINDING_T_STATE_C)
BUBBLE_READS(float, s_pressure, BUBBLE_BINDING_T_PRESSURE)
BUBBLE_READS(float, s_rhs, BUBBLE_BINDING_T_RHS)
BUBBLE_READS(vec4, s_operator, BUBBLE_BINDING_T_OPERATOR)
BUBBLE_READS(vec4, s_cell_coefficients, BUBBLE_BINDING_T_CELL_COEFFICIENTS)
BUBBLE_READS(vec4, s_cell_pos, BUBBLE_BINDING_T_CELL_POS)
BUBBLE_READS(vec4, s_cell_inv, BUBBLE_BINDING_T_CELL_INV)
BUBBLE_READS(vec4, s_cell_pu, BUBBLE_BINDING_T_CELL_PU)
BUBBLE_READS(vec4, s_cell_pv, BUBBLE_BINDING_T_CELL_PV)
BUBBLE_READS(vec4, s_face_u, BUBBLE_BINDING_T_FACE_U)
BUBBLE_READS(vec4, s_face_v, BUBBLE_BINDING_T_FACE_V)
BUBBLE_READS(vec4, s_coef, BUBBLE_BINDING_T_COEF)
BUBBLE_READS(uvec4, s_edges, BUBBLE_BINDING_T_EDGES)
BUBBLE_READS(uvec4, s_ghosts, BUBBLE_BINDING_T_GHOSTS)
BUBBLE_READS(uvec2, s_sources, BUBBLE_BINDING_T_SOURCES)
#undef BUBBLE_READS
// A texel of the view, or the storage buffer's element (an if, not ?:, so that only one side
// is compiled once the constant is known).
#define BUBBLE_READ(TEXELS, STORAGE, i) \
    if (kTexelReads) return texelFetch(TEXELS, i); \
    return STORAGE[i];

// SolverControl's first members, which passes only read (written in the command stream).
layout(set = 0, binding = BUBBLE_BINDING_CONSTANTS, std140) uniform Constants {
    StatePlaneCoefficients planes[BUBBLE_STATE_PLANES];
    FilmConstants film;
    AirWave air_waves[BUBBLE_AIR_WAVES];
} constants;

#ifdef BUBBLE_MULTIGRID
layout(push_constant) uniform Push { MultigridPush mg; };
uint passMode(FluidPush p) { return p.mode; }
#else
layout(push_constant) uniform Push { FluidPush pc; };
// The pass's mode, where its pipeline is made for one (fluid_pipelines.cpp): a constant, so
// the other modes' code is compiled out (CPU drivers run both sides of a branch).
layout(constant_id = 0) const uint kPassMode = kAnyPassMode;
uint passMode(FluidPush p) { return kPassMode != kAnyPassMode ? kPassMode : p.mode; }
#endif
// Whether the pass's pipeline is made for a step that stirs (constant 3): without, the splats'
// loop is compiled out. CPU drivers such as lavapipe run a loop's body once under a lane mask
// even where no lane takes it.
layout(constant_id = 3) const bool kStirred = true;
uint splatCount(FluidPush p) { return kStirred ? p.splat_count : 0u; }

// The accessors of fluid_access.h over these bindings.
vec4 loadState(int i) { BUBBLE_READ(t_state_in, s_state_in, i) }
vec4 loadStateB(int i) { BUBBLE_READ(t_state_b, s_state_b, i) }
vec4 loadStateC(int i) { BUBBLE_READ(t_state_c, s_state_c, i) }
float loadPressure(int i) {
    if (kTexelReads) return texelFetch(t_pressure, i).x;
    return s_pressure[i];
}
#ifdef BUBBLE_MULTIGRID_IN_ONE_WORKGROUP
// Passes follow each other within the dispatch, alternating between the two pressure buffers
// and writing right-hand sides, so they read what they wrote through the storage bindings.
bool mg_flip = false;
float loadIterate(int i) { return mg_flip ? pressure_out[i] : pressure[i]; }
float loadRhs(int i) { return rhs[i]; }
#else
float loadIterate(int i) { return loadPressure(i); }
float loadRhs(int i) {
    if (kTexelReads) return texelFetch(t_rhs, i).x;
    return s_rhs[i];
}
#endif
void storeRhs(int i, float value) { rhs[i] = value; }
vec4 loadCellPosition(int i) { BUBBLE_READ(t_cell_pos, s_cell_pos, i) }
vec4 loadCellInverseMetric(int i) { BUBBLE_READ(t_cell_inv, s_cell_inv, i) }
vec4 loadCellTangentU(int i) { BUBBLE_READ(t_cell_pu, s_cell_pu, i) }
vec4 loadCellTangentV(int i) { BUBBLE_READ(t_cell_pv, s_cell_pv, i) }
vec4 loadFaceU(int i) { BUBBLE_READ(t_face_u, s_face_u, i) }
vec4 loadFaceV(int i) { BUBBLE_READ(t_face_v, s_face_v, i) }
vec4 loadStencil(int i) { BUBBLE_READ(t_coef, s_coef, i) }
vec4 loadOperator(int i) { BUBBLE_READ(t_operator, s_operator, i) }
vec4 loadCellCoefficients(int i) { BUBBLE_READ(t_cell_coefficients, s_cell_coefficients, i) }
uvec4 loadPatchEdges(int patch_id) { BUBBLE_READ(t_edges, s_edges, patch_id) }
AirWave loadAirWave(uint k) { return constants.air_waves[k]; }
uvec4 loadGhostTexel(int k) { BUBBLE_READ(t_ghosts, s_ghosts, k) }
uvec2 loadSourceTexel(int k) {
    if (kTexelReads) return texelFetch(t_sources, k).xy;
    return s_sources[k];
}
#undef BUBBLE_READ
GhostEntry loadGhostEntry(uint k) {
    uvec4 e = loadGhostTexel(int(k));
    return GhostEntry(e.x, e.y, e.z, e.w);
}
uint loadAggregateWord(uint k) { return aggregates[k]; }
void storeAggregateWord(uint k, uint value) { aggregates[k] = value; }
GhostSource loadGhostSource(uint k) {
    uvec2 s = loadSourceTexel(int(k));
    return GhostSource(s.x, s.y);
}

#include "common/film_kernels.h"
#include "common/multigrid_kernels.h"

#ifdef BUBBLE_MULTIGRID
// A multigrid pass's ghost entry once its sources have their new values: their mean in the
// buffer the pass writes (pressure where `into_pressure`, else pressure_out). It is what
// computing the pass again at each source gives, for a few loads.
float ghostMeanOfWritten(GhostEntry e, bool into_pressure) {
    float sum = 0.0;
    for (uint s = 0u; s < e.count; ++s) {
        uint c = loadGhostSource(e.first + s).cell;
        sum += into_pressure ? pressure[c] : pressure_out[c];
    }
    return sum / float(e.count);
}
#endif

// A 1-D dispatch (ghost entries): this invocation's number.
uint flatInvocation() { return gl_WorkGroupID.x * BUBBLE_FLUID_WORKGROUP + gl_LocalInvocationIndex; }

#ifndef BUBBLE_MULTIGRID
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
    if (!(pc.h_reference > 0.0)) return 0.0;
    float volume = 0.0;
    for (uint f = 0u; f < control.film_count; ++f) volume += control.films[f].volume_target;
    return volume / control.film_area;
}

// The film that patch `patch_id` belongs to (films are patch ranges in order).
uint filmOfPatch(uint patch_id) {
    uint film = 0u;
    for (uint f = 1u; f < control.film_count; ++f)
        if (patch_id >= control.films[f].first_patch) film = f;
    return film;
}

uint loadCellFilm(int i) { return filmOfPatch(uint(i) / uint(fluidCellsPerPatch(pc.n))); }

// reduceToPartials per film: the workgroup's sums of `value` over the invocations of each film
// (an invocation's cells lie in patch gl_GlobalInvocationID.z), film f's at 2 f groups on.
void reduceFilmTotals(vec2 value) {
    uint film = filmOfPatch(gl_GlobalInvocationID.z);
    uint groups = gl_NumWorkGroups.x * gl_NumWorkGroups.y * gl_NumWorkGroups.z;
    uint group = gl_WorkGroupID.x + gl_NumWorkGroups.x * (gl_WorkGroupID.y + gl_NumWorkGroups.y * gl_WorkGroupID.z);
    for (uint f = 0u; f < control.film_count; ++f) {
        vec2 sum = subgroupAdd(film == f ? value : vec2(0.0));
        if (f > 0u) barrier(); // the film before's sums are read
        if (subgroupElect()) bubble_reduce[gl_SubgroupID] = sum;
        barrier();
        if (gl_LocalInvocationIndex == 0u) {
            sum = vec2(0.0);
            for (uint k = 0u; k < gl_NumSubgroups; ++k) sum += bubble_reduce[k];
            partials[2u * f * groups + group] = sum.x;
            partials[(2u * f + 1u) * groups + group] = sum.y;
        }
    }
}

// The push as addForces wants it: with the current mean thickness as buoyancy reference.
FluidPush forcesPush() {
    FluidPush p = pc;
    p.h_reference = currentMeanThickness();
    return p;
}

// Film volume in cell i: h sqrt(g) / N^2 (the cell's area).
float cellVolume(vec4 state, int i) { return state.z * loadCellPosition(i).w / float(pc.n * pc.n); }
// The film's volume and surfactant in cell i, for the corrections' sums.
vec2 cellTotals(vec4 state, int i) { return vec2(state.z, state.w) * (loadCellPosition(i).w / float(pc.n * pc.n)); }
#endif

#endif // BUBBLE_FLUID_BINDINGS_H
