// The surface flow's layout, the one description C++ and GLSL both include: the grid index,
// the descriptor bindings, the push-constant and control-buffer structs. The scheme's kernels
// are in fluid_kernels.h, laplacian.h and multigrid_kernels.h; what they read, they read
// through the accessors of fluid_access.h.
//
// Grid: every patch has an N x N cell-centred grid with a one-cell ghost ring, stride
// S = N + 2, C = S * S cells per patch, all patches in one array. Cell (x, y), x and y in
// [-1, N], of patch p has index p * C + (y + 1) * S + (x + 1) (fluidIndex). Parameter space of
// a patch is [0,1]^2, cell size 1/N. The state is BUBBLE_STATE_PLANES vec4 planes of the grid's
// cells, plane k of cell i at index i + k * cells (statePlaneOffset); what each component holds
// is the field table's (renderer/fluid/state_fields.h). Plane 0 is (u^1, u^2, h, G): the
// velocity's components in the patch's own (u, v) frame, film thickness in nm and the
// surfactant in mol/m^2, which the kernels give their physics (the film's in film_kernels.h);
// they carry every other component (what later rows add) as a scalar: advected, ghost-filled,
// diffused and corrected as the table's per-plane coefficients say. The pressure's multigrid levels follow the grid in the stencil
// and pressure arrays, each laid out like the grid with its own N (see FluidGrid::levels).
#ifndef BUBBLE_COMMON_FLUID_H
#define BUBBLE_COMMON_FLUID_H
#include "gpu_types.h"

// Workgroups are 8 x 8 tiles of one patch (x, y, patch: no integer division, which CPU
// drivers such as lavapipe run lane by lane); 1-D passes number their 64 invocations.
#define BUBBLE_FLUID_TILE 8
#define BUBBLE_FLUID_WORKGROUP 64
// Stencil passes over interior cells take a column of cells an invocation (fluid/columns.h), in
// workgroups of 8 x (rows of columns): how many of each is the device profile's
// (vk/device_profile.h), at most BUBBLE_FLUID_ROWS cells a column. The CPU driver's 4 x 4: 8 x 16
// cells, which a level of 16 cells a side fills (8 x 8 columns would leave half of their lanes
// idle there).
#define BUBBLE_FLUID_ROWS 4
#define BUBBLE_FLUID_MAX_SPLATS 2
#define BUBBLE_FLUID_MAX_LEVELS 16 // the patches' levels and the aggregates' below them
#define BUBBLE_MAX_FILMS 16 // films in one scene (mesh nodes that are not props)
#define BUBBLE_END_DISPATCHES 4 // the shapes of the projection's end's dispatches (kEnd*)
#define BUBBLE_STATE_PLANES 1
#define BUBBLE_AIR_WAVES 8 // plane waves of the ambient air flow's stream function: 4 octaves of 2

// Descriptor bindings of every fluid pass (one set layout for all). Storage buffers first:
// what passes write, or update in place.
#define BUBBLE_BINDING_STATE_IN 0
#define BUBBLE_BINDING_STATE_OUT 1
#define BUBBLE_BINDING_PRESSURE 2
#define BUBBLE_BINDING_RHS 3
#define BUBBLE_BINDING_PRESSURE_OUT 4
#define BUBBLE_BINDING_PRESSURE_PREVIOUS 5
#define BUBBLE_BINDING_PARTIALS 6
#define BUBBLE_BINDING_CONTROL 7
#define BUBBLE_BINDING_SCHEDULE 8
#define BUBBLE_BINDING_OPERATOR 9          // the multigrid's operator on every level (see SolverControl)
#define BUBBLE_BINDING_CELL_COEFFICIENTS 10 // the film's per-cell coefficients it is built from, every level
#define BUBBLE_BINDING_AGGREGATES 11 // the aggregate levels' tables and their operators' entries (kAggregate*)
#define BUBBLE_STORAGE_BINDINGS 12
// Then what stencils read, as uniform texel buffers (the state and pressure ones view the
// storage buffers above), in this order: the pass's state buffers, then the grid's arrays.
#define BUBBLE_BINDING_T_STATE_IN 12
#define BUBBLE_BINDING_T_STATE_B 13
#define BUBBLE_BINDING_T_STATE_C 14
#define BUBBLE_BINDING_T_PRESSURE 15
#define BUBBLE_BINDING_T_RHS 16
#define BUBBLE_BINDING_T_OPERATOR 17
#define BUBBLE_BINDING_T_CELL_COEFFICIENTS 18
#define BUBBLE_BINDING_T_CELL_POS 19
#define BUBBLE_BINDING_T_CELL_INV 20
#define BUBBLE_BINDING_T_CELL_PU 21
#define BUBBLE_BINDING_T_CELL_PV 22
#define BUBBLE_BINDING_T_FACE_U 23
#define BUBBLE_BINDING_T_FACE_V 24
#define BUBBLE_BINDING_T_COEF 25
#define BUBBLE_BINDING_T_EDGES 26
#define BUBBLE_BINDING_T_GHOSTS 27
#define BUBBLE_BINDING_T_SOURCES 28
// Last, the step's constants (SolverControl's planes, film and air waves) as a uniform buffer
// over the control buffer's start: CPU drivers such as lavapipe load a storage buffer lane by
// lane even where every lane reads the same address.
#define BUBBLE_BINDING_CONSTANTS 29
// Then the texel bindings' buffers again as read-only storage buffers, in the same order
// (BUBBLE_BINDING_T_x + BUBBLE_READS_FROM_TEXELS): what stencils read where the device profile
// reads through plain storage loads (texel_reads off), which a GPU serves from the same caches.
#define BUBBLE_BINDING_READS 30
#define BUBBLE_READS_FROM_TEXELS (BUBBLE_BINDING_READS - BUBBLE_BINDING_T_STATE_IN)
#define BUBBLE_BINDINGS (BUBBLE_BINDING_READS + BUBBLE_BINDING_CONSTANTS - BUBBLE_BINDING_T_STATE_IN)

BUBBLE_GPU_BEGIN

// At most 128 bytes: lavapipe's push-constant limit.
struct FluidPush {
    vec4 gravity;        // world gravity direction (xyz, unit), magnitude in w (m/s^2)
    vec4 splat_pos[BUBBLE_FLUID_MAX_SPLATS];   // world centre (xyz), radius (w)
    vec4 splat_force[BUBBLE_FLUID_MAX_SPLATS]; // world force per unit mass (xyz), the film it stirs + 1 (w; 0: all)
    uint n;              // cells per patch side
    uint patches;
    uint splat_count;
    uint mode;           // pass-specific: reduction kind, forces on or off, entry count, ...
    float dt;
    float h_reference;   // mean thickness (buoyancy reference), nm
    float buoyancy;      // force per unit relative thickness excess, per unit gravity
    float coefficient;   // pass-specific: diffusion sweep weight, drainage kappa, evaporation nm/s
    float time;          // simulated seconds at the start of the step (the ambient air flow's clock)
    uint pad0, pad1, pad2;
};

// The film's physics (fluid/step_plan.cpp sets it from FluidParams in SI units; lengths here
// in scene units, thickness in nm). Stam's model (kModelStam) reads only `model`.
struct FilmConstants {
    uint model;           // kModelStam or kModelChemomechanical
    float marangoni;      // 2 RT dt / (rho s^2 1e-9 m/nm): a cell's Marangoni coefficient is marangoni / (h + friction_nm)
    float friction_nm;    // c = dt k_air / rho, in nm: the air's drag as a film thickness
    float gravity;        // scene units / s^2
    float air_speed;      // RMS speed of the ambient air flow, scene units / s (0: none; its waves in SolverControl)
    float surfactant_floor; // mol/m^2: the smallest G the implicit solve divides by
    float dt;
    float pad0, pad1, pad2, pad3, pad4;
};

// One plane wave of the ambient air flow's stream function psi = sum a sin(k . x + w t + phi)
// (film_kernels.h's airVelocity), from the seed on the host (fluid/step_plan.cpp).
struct AirWave {
    vec4 wave;  // k (1 / scene unit) in xyz, phi in w
    vec4 rate;  // w (1 / s) in x, a (scene units^2 / s) in y
};

// What the passes do with each plane's components, from the field table (the host records them
// into the control buffer at every step).
struct StatePlaneCoefficients {
    vec4 kappa_dt;      // implicit diffusion: diffusivity x dt (0: none)
    vec4 correction;    // the correction that keeps its total: 1 the film volume's, 2 the surfactant's, 0 none
};

// The multigrid passes' push constants: the level they work on and its finer or coarser
// neighbour.
struct MultigridPush {
    uint n;            // cells per patch side of this level
    uint patches;
    uint base;         // its first cell in the concatenated arrays
    uint ghost_first;  // its ghost entries, 4n + 4 per patch
    uint other_n;      // the level read besides: the finer (restriction) or coarser (prolongation)
    uint other_base;
    uint stage_first;  // the coarse cycle: its stages of the V-cycle schedule, [first, first + count)
    float omega;       // Jacobi weight
    uint level;        // this level's number (0: the grid)
    uint stage_count;
    float weight;      // > 0: a Chebyshev sweep (MultigridStage's weight and flags)
    uint stage_flags;
};

// One stage of the V-cycle schedule (fluid/multigrid_schedule.h builds the table; the CPU
// reference, the GPU recorder and the coarse-cycle kernel all run it): a level pass of `kind`
// on `level`, reading the iterate in one pressure buffer and writing the other.
struct MultigridStage {
    uint kind;   // kMultigridSmooth, kMultigridRestrict, kMultigridProlong
    uint level;
    uint flags;  // kStageFlipped: reads pressure_b, writes pressure (else the other way round);
                 // kStageOlderIsZero: a Chebyshev sweep whose iterate two sweeps back is zero
    float weight; // > 0: a Chebyshev sweep of the coarsest level, blending with that iterate
};

// Where a level lies in the concatenated arrays (the coarse cycle builds its passes' pushes
// from these); an aggregate level has n 0, its number among them as ghost_first, its rows.
struct LevelLayout {
    uint n;
    uint base;
    uint ghost_first;
    uint rows;
};

// A ghost cell and where its value comes from: `count` sources starting at `first`.
struct GhostEntry {
    uint ghost;
    uint first;
    uint count;
    uint pad;
};

// A source cell and the signed permutation (packed 2 bits per entry, +1) that takes its
// vector components into the ghost's frame.
struct GhostSource {
    uint cell;
    uint transform;
};

// Indirect dispatch arguments for the pressure's V-cycles, and solver figures, on the GPU.
// Once the solve converges the arguments drop to zero groups: later cycles do nothing.
// level_args holds a dispatch's (x, y, z) per part of a level (kLevelWhole, kLevelInterior,
// kLevelGhosts: levelArgsIndex), level_groups the x count each takes while the solve goes on.
//
// The multigrid solves A x = b with A the operator buffer's stencil per cell of every level:
// (a11 of the left face, a22 of the bottom face, a12 of the bottom-left corner, diagonal term
// d): (A x)_i = d_i x_i + the Laplace-Beltrami form of laplacian.h with these coefficients.
// Stam's model solves for the pressure with the grid's own stencil and d = 0; the
// chemomechanical film for the change of surfactant, with the stencil weighted by the film's
// Marangoni coefficient and d its compressibility (film_kernels.h).
// What the corrections keep of one film, and its partials' place (the sums' passes write each
// film's partials after the one before's: 2 x groups floats a film).
struct FilmTotals {
    float volume;            // film volume before the correction
    float scale;             // volume correction factor
    float volume_target;     // what the volume must be
    float surfactant;        // the surfactant's total before its correction
    float surfactant_scale;  // its correction factor
    float surfactant_target; // what its total must be
    float evaporation;       // nm/s
    uint first_patch;
};

struct SolverControl {
    StatePlaneCoefficients planes[BUBBLE_STATE_PLANES];
    FilmConstants film;
    AirWave air_waves[BUBBLE_AIR_WAVES];
    uint level_args[3 * 3 * BUBBLE_FLUID_MAX_LEVELS];
    uint single_args[3];    // one group: the residual check, the coarse cycle
    uint level_groups[3 * BUBBLE_FLUID_MAX_LEVELS];
    LevelLayout level_layout[BUBBLE_FLUID_MAX_LEVELS];
    uint levels;
    uint iterations;     // V-cycles done this step
    float residual;      // relative residual at the last check
    float rhs_norm2;     // |b|^2
    float film_area;     // the surface's area (the films' volume targets / film_area: the mean thickness)
    uint max_iterations;
    float tolerance;
    // The projection's end (the gradient's subtraction and the passes after it, kEnd*) where a
    // submission records it behind V-cycles that may not suffice: its dispatches' arguments,
    // zero groups while the solve goes on, and the x counts they take once it has stopped.
    uint end_args[3 * BUBBLE_END_DISPATCHES];
    uint end_groups[BUBBLE_END_DISPATCHES];
    // The film operator's coarser levels restricted and built anew within the solve, once a
    // V-cycle has found them stale: the two dispatches of each level (filmArgsIndex), zero
    // groups unless it just has, and the x counts they take then.
    uint film_args[3 * 2 * BUBBLE_FLUID_MAX_LEVELS];
    uint film_groups[2 * BUBBLE_FLUID_MAX_LEVELS];
    uint film_rebuilt; // the V-cycles done when this step's solve found them stale (0: it has not; kFilmLevelsCurrent)
    // The scene's films (patch ranges, FluidParams::films), each keeping its own totals.
    uint film_count;
    FilmTotals films[BUBBLE_MAX_FILMS];
};

BUBBLE_GPU_END

#ifdef __cplusplus
// The structs above are std430 blocks in GLSL: every member's offset there is the running sum
// of the sizes before it (vec4s first, then 4-byte scalars and arrays of them), which these
// pin on the C++ side.
#include <cstddef>
static_assert(sizeof(bubble::gpu::FluidPush) <= 128, "FluidPush: lavapipe's push-constant limit");
static_assert(offsetof(bubble::gpu::FluidPush, time) == 48 + 32 * BUBBLE_FLUID_MAX_SPLATS);
static_assert(offsetof(bubble::gpu::FluidPush, n) == 16 + 32 * BUBBLE_FLUID_MAX_SPLATS &&
              offsetof(bubble::gpu::FluidPush, coefficient) == 44 + 32 * BUBBLE_FLUID_MAX_SPLATS);
static_assert(sizeof(bubble::gpu::StatePlaneCoefficients) == 32);
static_assert(sizeof(bubble::gpu::MultigridPush) == 48 && offsetof(bubble::gpu::MultigridPush, stage_flags) == 44);
static_assert(sizeof(bubble::gpu::MultigridStage) == 16 && offsetof(bubble::gpu::MultigridStage, weight) == 12);
static_assert(sizeof(bubble::gpu::LevelLayout) == 16 && sizeof(bubble::gpu::GhostEntry) == 16 &&
              sizeof(bubble::gpu::GhostSource) == 8);
static_assert(sizeof(bubble::gpu::FilmConstants) == 48);
static_assert(sizeof(bubble::gpu::AirWave) == 32);
#define BUBBLE_PLANE_BYTES (32 * BUBBLE_STATE_PLANES + 48 + 32 * BUBBLE_AIR_WAVES)
static_assert(offsetof(bubble::gpu::SolverControl, level_args) == BUBBLE_PLANE_BYTES &&
              offsetof(bubble::gpu::SolverControl, single_args) == BUBBLE_PLANE_BYTES + 4 * 9 * BUBBLE_FLUID_MAX_LEVELS &&
              offsetof(bubble::gpu::SolverControl, level_layout) == BUBBLE_PLANE_BYTES + 4 * (12 * BUBBLE_FLUID_MAX_LEVELS + 3) &&
              offsetof(bubble::gpu::SolverControl, levels) == BUBBLE_PLANE_BYTES + 4 * (16 * BUBBLE_FLUID_MAX_LEVELS + 3) &&
              sizeof(bubble::gpu::SolverControl) ==
                  BUBBLE_PLANE_BYTES + 4 * (24 * BUBBLE_FLUID_MAX_LEVELS + 12 + 4 * BUBBLE_END_DISPATCHES) + 32 * BUBBLE_MAX_FILMS);
static_assert(sizeof(bubble::gpu::FilmTotals) == 32);
#undef BUBBLE_PLANE_BYTES
#endif

#ifdef __cplusplus
namespace bubble::gpu {
#endif

// The grid index (see the top of this file), for the kernels, the film's fragment shader and
// the C++ grid alike.
BUBBLE_INLINE int fluidStride(uint n) { return int(n) + 2; }
BUBBLE_INLINE int fluidCellsPerPatch(uint n) { return (int(n) + 2) * (int(n) + 2); }
BUBBLE_INLINE int fluidIndex(uint n, int patch_id, int x, int y) {
    return patch_id * fluidCellsPerPatch(n) + (y + 1) * fluidStride(n) + (x + 1);
}

// The factor a state component with correction code c (StatePlaneCoefficients) is multiplied by,
// given the volume's and the surfactant's factors: c (2 - c) picks 1, c (c - 1) / 2 picks 2.
BUBBLE_INLINE vec4 correctionFactor(vec4 c, float volume_scale, float surfactant_scale) {
    return vec4(1.0f) + c * (vec4(2.0f) - c) * (volume_scale - 1.0f) + c * (c - vec4(1.0f)) * (0.5f * (surfactant_scale - 1.0f));
}

// Where plane k of the state starts: the grid's cell count times k.
BUBBLE_INLINE int statePlaneOffset(uint n, uint patches, uint plane) { return int(plane * patches) * fluidCellsPerPatch(n); }

BUBBLE_CONST uint kEdgeBoundary = 0u;
BUBBLE_CONST uint kModelStam = 0u;             // incompressible flow, thickness drained and buoyant
BUBBLE_CONST uint kModelChemomechanical = 1u;  // compressible film held up by its surfactant
BUBBLE_CONST uint kMultigridSelf = 0xffffffffu; // a multigrid item that is its own source
BUBBLE_CONST uint kAnyPassMode = 0xffffffffu;   // a pass's pipeline that reads FluidPush::mode
// What a multigrid level pass computes.
BUBBLE_CONST uint kMultigridSmooth = 0u;   // one damped Jacobi sweep
BUBBLE_CONST uint kMultigridRestrict = 1u; // the finer level's residual as right-hand side, and the first sweep from zero
BUBBLE_CONST uint kMultigridProlong = 2u;  // the iterate plus the coarser level's correction
BUBBLE_CONST uint kMultigridProlongAggregate = 3u; // the same from the first aggregate level (one unknown a patch)
BUBBLE_CONST uint kMultigridGalerkin = 4u; // an aggregate level's operator from the finer level's (aggregate passes only)
BUBBLE_CONST uint kMultigridGalerkinProduct = 5u; // aggregate level 0's A P, which its operator P^T (A P) sums
// What part of a level a multigrid pass covers.
BUBBLE_CONST uint kLevelWhole = 0u;    // interior cells and ghost entries
BUBBLE_CONST uint kLevelInterior = 1u; // interior cells, in columns (fluid/columns.h)
BUBBLE_CONST uint kLevelGhosts = 2u;   // ghost entries
BUBBLE_CONST uint kStageFlipped = 1u;
BUBBLE_CONST uint kStageOlderIsZero = 2u;
// SolverControl::film_rebuilt where the step restricted the film's coarser levels itself.
BUBBLE_CONST uint kFilmLevelsCurrent = 0xffffffffu;
// The shapes of the projection's end's dispatches (SolverControl::end_args).
BUBBLE_CONST uint kEndColumns = 0u;  // over the interior cells in columns
BUBBLE_CONST uint kEndInterior = 1u; // over the interior cells in 8 x 8 tiles
BUBBLE_CONST uint kEndGhosts = 2u;   // over the ghost entries
BUBBLE_CONST uint kEndSingle = 3u;   // one workgroup

// Whether the solve, going on after its V-cycle number `cycles` took the relative residual from
// `before` to `after`, has the film operator's coarser levels rebuilt from the step's own
// coefficients before the next (FilmCoarseLevels): where that cycle left more than half of it
// (about a tenth with levels of the step's own; with stale ones, where the film changed fast, it
// may grow), or where the solve goes past two cycles (kept levels cost a long solve more cycles
// than their rebuilding, a third of a cycle, costs).
BUBBLE_INLINE bool rebuildsCoarseFilmLevels(float before, float after, uint cycles) { return after > 0.5f * before || cycles >= 2u; }

// Where the indirect arguments of a pass over `part` of `level` start in SolverControl's
// level_args (and its x count in level_groups, divided by 3).
BUBBLE_INLINE uint levelArgsIndex(uint part, uint level) { return 3u * (part * uint(BUBBLE_FLUID_MAX_LEVELS) + level); }
// The same in film_args for the film's restriction (pass 0) or operator (1) of `level`.
BUBBLE_INLINE uint filmArgsIndex(uint pass, uint level) { return 3u * (2u * level + pass); }

// Signed permutation m (columns m0, m1) from its packed form: entries + 1 in 2 bits each.
BUBBLE_INLINE ivec2 transformColumn(uint code, uint column) {
    uint bits = code >> (4u * column);
    return ivec2(int(bits & 3u) - 1, int((bits >> 2u) & 3u) - 1);
}

// Translation part of an edge transform (bits 8..11): entries + 1 in 2 bits each.
BUBBLE_INLINE vec2 transformOffset(uint code) {
    return vec2(float(int((code >> 8u) & 3u) - 1), float(int((code >> 10u) & 3u) - 1));
}

BUBBLE_INLINE vec2 applyTransform(uint code, vec2 v) {
    ivec2 c0 = transformColumn(code, 0u);
    ivec2 c1 = transformColumn(code, 1u);
    return vec2(float(c0.x) * v.x + float(c1.x) * v.y, float(c0.y) * v.x + float(c1.y) * v.y);
}

// The inverse of a signed permutation is its transpose.
BUBBLE_INLINE vec2 applyTransformInverse(uint code, vec2 v) {
    ivec2 c0 = transformColumn(code, 0u);
    ivec2 c1 = transformColumn(code, 1u);
    return vec2(float(c0.x) * v.x + float(c0.y) * v.y, float(c1.x) * v.x + float(c1.y) * v.y);
}

// Below the patches' coarsest level, where it has many patches, an aggregate level (level 0 of
// the aggregates; the tables have room for more): one unknown a patch, interpolated to the
// patches' coarsest level bilinearly as a level of one cell a patch side would be
// (prolongedCorrection, across edges and around vertices) by P, with the Galerkin operator
// P^T A P, a sparse matrix, and the restriction P^T. Its tables are words of the aggregates
// buffer (FluidGrid::aggregates): kAggregateHeader words a level at kAggregateHeader * level,
// each naming where a table starts (absolute word offsets):
BUBBLE_CONST uint kAggregateHeader = 16u;
BUBBLE_CONST uint kAggregateRows = 0u;      // its unknowns
BUBBLE_CONST uint kAggregateBase = 1u;      // the first of them in the pressure and right-hand side arrays
BUBBLE_CONST uint kAggregateRowStart = 2u;  // rows + 1: each row's first entry (entries numbered within the level)
BUBBLE_CONST uint kAggregateColumns = 3u;   // per entry: the unknown it couples to (absolute)
BUBBLE_CONST uint kAggregateValues = 4u;    // per entry: its value (float bits), built by kMultigridGalerkin
BUBBLE_CONST uint kAggregateDiagonal = 5u;  // per row: its diagonal entry
BUBBLE_CONST uint kAggregateChildStart = 6u; // rows + 1: each row's first child (word offsets; a child is 2 words)
BUBBLE_CONST uint kAggregateTermStart = 8u; // entries + 1: each entry's first term (word offsets)
BUBBLE_CONST uint kAggregateFineN = 9u;     // level 0: cells a side of the patches' coarsest level
BUBBLE_CONST uint kAggregateEntries = 10u;
BUBBLE_CONST uint kAggregateProductValues = 11u;    // level 0: the entries of A P (per cell and patch)
BUBBLE_CONST uint kAggregateProductTermStart = 12u; // level 0: their terms
BUBBLE_CONST uint kAggregateProductEntries = 13u;
BUBBLE_CONST uint kAggregateProlongStart = 14u; // level 0: per cell of the patches' coarsest level (from its base), its row of P (word offsets)
// A child is a cell of the patches' coarsest level and its weight in P (float bits); a row of P
// is pairs of an unknown and its weight. A term is 3 words: a cell of the patches' coarsest
// level, the position of the stencil's weight it takes (0 the cell itself, 1 .. 8 laplacianOf's
// neighbours in order) and its fraction (float bits); or, position kAggregateEntryTerm, a value
// word (of A P) and its fraction.
BUBBLE_CONST uint kAggregateEntryTerm = 9u;

// Rows per patch of a multigrid level pass: n of interior cells, then the patch's 4n + 4
// ghost entries (the table keeps them in patch order), n to a row.
BUBBLE_INLINE uint multigridRows(uint n) { return n + (4u * n + 4u + n - 1u) / n; }

#ifdef __cplusplus
} // namespace bubble::gpu
#endif

#endif // BUBBLE_COMMON_FLUID_H
