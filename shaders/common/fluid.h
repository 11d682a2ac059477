// The surface flow's scheme, written once for the GLSL kernels and the C++ reference.
//
// Layout: every patch has an N x N cell-centred grid with a one-cell ghost ring, stride
// S = N + 2, C = S * S cells per patch, all patches in one array. Cell (x, y), x and y in
// [-1, N], of patch p has index p * C + (y + 1) * S + (x + 1). Parameter space of a patch is
// [0,1]^2, cell size 1/N. The state is a vec4 per cell: (u^1, u^2, h, dye): the velocity's
// components in the patch's own (u, v) frame, film thickness in nm, and a passive dye.
//
// The includer defines accessors before including the kernel section (BUBBLE_FLUID_KERNELS):
//   STATE(i), STATE_B(i), STATE_C(i)  vec4 states read   PRESSURE(i) / RHS(i)  floats
//   CELL_POS(i) (xyz, sqrt g)  CELL_INV(i) (g^11, g^12, g^22, -)  CELL_PU(i), CELL_PV(i)
//   FACE_U(i), FACE_V(i)  (a = sqrt g g^aa, sqrt g, drain coefficient, a n l: stratification)
//   COEF(i) (a11 of the left face, a22 of the bottom face, a12 of the bottom-left corner, 1 / A_ii)
//   EDGES(p) uvec4: per edge, neighbour + 1 (0: boundary) in bits 0..19, transform in 20..31
//
// The pressure's multigrid levels follow the grid in the COEF and pressure arrays, each laid
// out like the grid with its own N (see FluidGrid::levels).
#ifndef BUBBLE_COMMON_FLUID_H
#define BUBBLE_COMMON_FLUID_H
#include "gpu_types.h"

// Workgroups are 8 x 8 tiles of one patch (x, y, patch: no integer division, which CPU
// drivers such as lavapipe run lane by lane); 1-D passes number their 64 invocations.
#define BUBBLE_FLUID_TILE 8
#define BUBBLE_FLUID_WORKGROUP 64
#define BUBBLE_FLUID_MAX_SPLATS 2
#define BUBBLE_FLUID_MAX_LEVELS 12

BUBBLE_GPU_BEGIN

// 128 bytes: lavapipe's push-constant limit.
struct FluidPush {
    vec4 gravity;        // world gravity direction (xyz, unit), magnitude in w (m/s^2)
    vec4 splat_pos[BUBBLE_FLUID_MAX_SPLATS];   // world centre (xyz), radius (w)
    vec4 splat_force[BUBBLE_FLUID_MAX_SPLATS]; // world force per unit mass (xyz)
    vec4 kappa_dt;       // implicit diffusion per component: (viscosity, viscosity, thickness, dye) * dt
    uint n;              // cells per patch side
    uint patches;
    uint splat_count;
    uint mode;           // pass-specific: reduction kind, forces on or off, entry count, ...
    float dt;
    float h_reference;   // mean thickness (buoyancy reference), nm
    float buoyancy;      // force per unit relative thickness excess, per unit gravity
    float coefficient;   // pass-specific: diffusion sweep weight, drainage kappa, evaporation nm/s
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
    uint sweeps;       // Jacobi sweeps of the coarsest level's solve
    float omega;       // Jacobi weight
    uint level;        // this level's number (0: the grid)
    float rho;         // the coarsest level's damped-Jacobi spectral radius, for its Chebyshev weights
};

// Where a level lies in the concatenated arrays (the coarse cycle builds its passes' pushes
// from these).
struct LevelLayout {
    uint n;
    uint base;
    uint ghost_first;
    uint pad;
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
struct SolverControl {
    uint level_args[3 * BUBBLE_FLUID_MAX_LEVELS]; // a pass over one level's cells and ghosts
    uint residual_args[3];  // the residual over the finest level
    uint single_args[3];    // one group: the residual check, the coarsest solve
    uint level_groups[BUBBLE_FLUID_MAX_LEVELS];
    LevelLayout level_layout[BUBBLE_FLUID_MAX_LEVELS];
    uint residual_groups;
    uint levels;
    uint iterations;     // V-cycles done this step
    float residual;      // relative residual at the last check
    float rhs_norm2;     // |b|^2
    float volume;        // film volume before the correction
    float scale;         // volume correction factor
    float volume_target; // what the volume must be
    float film_area;     // the surface's area (volume_target / film_area: the mean thickness)
    uint max_iterations;
    float tolerance;
};

BUBBLE_GPU_END

#ifdef __cplusplus
namespace bubble::gpu {
#endif

BUBBLE_CONST uint kEdgeBoundary = 0u;
BUBBLE_CONST uint kMultigridSelf = 0xffffffffu; // a multigrid item that is its own source
// What a multigrid level pass computes.
BUBBLE_CONST uint kMultigridSmooth = 0u;   // one damped Jacobi sweep
BUBBLE_CONST uint kMultigridRestrict = 1u; // the finer level's residual as right-hand side, and the first sweep from zero
BUBBLE_CONST uint kMultigridProlong = 2u;  // the iterate plus the coarser level's correction
// What part of a level a multigrid pass covers.
BUBBLE_CONST uint kLevelWhole = 0u;    // interior cells and ghost entries
BUBBLE_CONST uint kLevelInterior = 1u; // interior cells
BUBBLE_CONST uint kLevelGhosts = 2u;   // ghost entries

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

// Rows per patch of a multigrid level pass: n of interior cells, then the patch's 4n + 4
// ghost entries (the table keeps them in patch order), n to a row.
BUBBLE_INLINE uint multigridRows(uint n) { return n + (4u * n + 4u + n - 1u) / n; }

#ifdef __cplusplus
} // namespace bubble::gpu
#endif

#endif // BUBBLE_COMMON_FLUID_H
