// The burst's layout, shared by C++ and GLSL: a film that ruptures opens a hole whose rim runs
// over the surface at the Taylor-Culick speed (film-physics.md section 5). Its record is one
// vec4 per cell of the flow's grid (fluid.h's index, ghost ring included):
//   x: arrival time T of the front, seconds after the burst began (kBurstNever: not yet);
//   y: the liquid the rim holds in this cell, as a thickness over the cell (nm); behind the
//      front, a droplet (what a shedding rim left, or rims that met);
//   z: what each neighbour still holding film takes from this cell this sub-step (give pass);
//   w: 1 once the front has swept the cell's film into the rim.
// The film is gone where T <= the burst clock. The kernels are in burst_kernels.h.
#ifndef BUBBLE_COMMON_BURST_H
#define BUBBLE_COMMON_BURST_H
#include "gpu_types.h"

#define BUBBLE_BURST_BINDING_IN 0      // the record a pass reads (storage, read-only)
#define BUBBLE_BURST_BINDING_OUT 1     // the record it writes (the ghost pass: the one it fills in place)
#define BUBBLE_BURST_BINDING_FILM 2    // the flow's state, plane 0 (u, h, G): frozen while the film bursts
#define BUBBLE_BURST_BINDING_COUNTS 3  // BurstCounts, host-visible
#define BUBBLE_BURST_BINDING_CELL_POS 4
#define BUBBLE_BURST_BINDING_EDGES 5
#define BUBBLE_BURST_BINDING_GHOSTS 6
#define BUBBLE_BURST_BINDING_SOURCES 7
#define BUBBLE_BURST_BINDING_DRAW 8    // the draw pass's output: the state as the film's shader reads it, then the droplets
#define BUBBLE_BURST_BINDING_CELL_NORMAL 9
#define BUBBLE_BURST_BINDINGS 10
#define BUBBLE_BURST_RELAX_PASSES 2    // Jacobi updates of the front per sub-step (it moves half a cell at most)

BUBBLE_GPU_BEGIN

struct BurstPush {
    vec4 origin;          // a poke: world position (xyz), the burst time it ruptures at (w)
    vec4 gravity;         // scene units / s^2 (xyz); w: the share of swept cells whose rim sheds a droplet
    uint n;               // cells per patch side
    uint patches;
    uint mode;            // the ghost pass: ghost entries; the seed pass: kSeedRupture or kSeedPoint
    uint pad0;
    float time;           // the burst clock at the end of this sub-step, s
    float rupture_nm;     // the film ruptures below this thickness
    float tension;        // surface tension of the clean surface, N/m
    float rt;             // gas constant x temperature, J/mol (sigma = tension - rt G)
    float metres_per_unit;
    float seed_radius;    // scene units: cells this close to a poke start from their straight distance
    float pad1, pad2;
};

// What the GPU counts for the host as passes run.
struct BurstCounts {
    uint seeded; // cells a seed pass started the front in
    uint swept;  // cells whose film the rim has taken
};

BUBBLE_GPU_END

#ifdef __cplusplus
static_assert(sizeof(bubble::gpu::BurstPush) == 80);
#endif

#ifdef __cplusplus
namespace bubble::gpu {
#endif
BUBBLE_CONST float kBurstNever = 1e30f;
BUBBLE_CONST uint kSeedRupture = 0u;
BUBBLE_CONST uint kSeedPoint = 1u;
// The draw pass writes the front's signed distance (scene units, > 0 where film is left)
// clamped to this many cells: enough for the shader's anti-aliased edge.
BUBBLE_CONST float kBurstDrawCells = 4.0f;
// A cell whose rim sheds a droplet keeps this much of what it would pass on.
BUBBLE_CONST float kDropletShare = 0.25f;
#ifdef __cplusplus
} // namespace bubble::gpu
#endif

#endif // BUBBLE_COMMON_BURST_H
