// The burst's kernels, shared verbatim by the GLSL passes (shaders/burst/) and the C++
// reference (renderer/burst/cpu_burst.cpp): each does the work of one cell or one ghost entry.
// One sub-step of the burst clock (renderer/burst/burst_solver.h) runs
//   relax, ghosts, relax, ghosts: the front's arrival time, |grad T| = 1 / v on the surface;
//   give, ghosts, take, ghosts:   the film the front passed goes into the rim, which moves on
//                                 with the front to the cells that still hold film.
// Neighbours are the four across a cell's faces, over patch edges through the ghost ring (a
// ghost holds the very cell across the edge), so the hole stays round across patches and
// corners of any valence; the surface's boundary is a wall.
#ifndef BUBBLE_COMMON_BURST_KERNELS_H
#define BUBBLE_COMMON_BURST_KERNELS_H
#include "burst.h"
#include "fluid.h"
#include "burst_access.h"

// The Taylor-Culick speed sqrt(2 sigma / (rho h)) of the film a cell holds, in scene units per
// second, with sigma = tension - RT G from its surfactant (at least a fifth of the clean
// surface's: a saturated layer) and h at least 1 nm.
float rimSpeed(BurstPush p, vec4 film) {
    float sigma = max(p.tension - p.rt * film.w, 0.2f * p.tension);
    float h = max(film.z, 1.0f) * 1e-9f;
    return sqrt(2.0f * sigma / (1000.0f * h)) / p.metres_per_unit;
}

// A cell's own random number in [0, 1) (an integer hash: the same on every device).
float burstRandom(uint x) {
    x ^= x >> 16u;
    x *= 0x7feb352du;
    x ^= x >> 15u;
    x *= 0x846ca68bu;
    x ^= x >> 16u;
    return float(x >> 8u) / 16777216.0f;
}

// The cell across side k (0 bottom, 1 right, 2 top, 3 left, as the grid's edges) of interior
// cell (x, y), or -1 where that side is the surface's boundary.
ivec2 burstSideStep(uint k) { return k == 0u ? ivec2(0, -1) : k == 1u ? ivec2(1, 0) : k == 2u ? ivec2(0, 1) : ivec2(-1, 0); }
int burstNeighbour(uint n, int patch_id, int x, int y, uint k) {
    ivec2 d = burstSideStep(k);
    int nx = x + d.x, ny = y + d.y;
    bool outside = nx < 0 || ny < 0 || nx >= int(n) || ny >= int(n);
    if (outside && loadPatchEdges(patch_id)[int(k)] == 0u) return -1;
    return fluidIndex(n, patch_id, nx, ny);
}

// A planar front through A at ta and B at tb reaching C (world positions): the time it arrives
// at C with slowness s, or kBurstNever when it would come from outside the triangle's angle at
// C (then an edge update is the one that holds). |grad T| = s in the triangle's plane.
float burstTriangleUpdate(vec3 c, vec3 a, float ta, vec3 b, float tb, float s) {
    if (ta >= 0.5f * kBurstNever || tb >= 0.5f * kBurstNever) return kBurstNever;
    vec3 e1 = a - c, e2 = b - c;
    float m11 = dot(e1, e1), m12 = dot(e1, e2), m22 = dot(e2, e2);
    float det = m11 * m22 - m12 * m12;
    if (det <= 1e-12f * m11 * m22) return kBurstNever;
    // T = ta + t at C: with r = (ta - T, tb - T) the gradient's Gram-weighted length r^T M^-1 r
    // must be s^2, a quadratic in t; its later root is the arrival.
    float delta = tb - ta;
    float qa = (m11 + m22 - 2.0f * m12) / det;
    float qb = (m11 - m12) * delta / det;
    float qc = m11 * delta * delta / det - s * s;
    float disc = qb * qb - qa * qc;
    if (disc < 0.0f) return kBurstNever;
    float t = (qb + sqrt(disc)) / qa;
    // The gradient alpha e1 + beta e2, (alpha, beta) = M^-1 r: it must point away from both.
    float r1 = -t, r2 = delta - t;
    float alpha = (m22 * r1 - m12 * r2) / det, beta = (m11 * r2 - m12 * r1) / det;
    if (alpha > 0.0f || beta > 0.0f) return kBurstNever;
    return ta + t;
}

// One Jacobi update of interior cell (x, y): the earliest arrival over its edge and triangle
// neighbours, never later than what it holds.
vec4 burstRelax(BurstPush p, int patch_id, int x, int y) {
    int i = fluidIndex(p.n, patch_id, x, y);
    vec4 b = loadBurst(i);
    vec3 c = vec3(loadCellPosition(i));
    float s = 1.0f / rimSpeed(p, loadFilm(i));
    float t[4];
    vec3 at[4];
    bool open[4];
    for (uint k = 0u; k < 4u; ++k) {
        int j = burstNeighbour(p.n, patch_id, x, y, k);
        open[k] = j >= 0;
        t[k] = open[k] ? loadBurst(j).x : kBurstNever;
        at[k] = open[k] ? vec3(loadCellPosition(j)) : c;
        if (open[k] && t[k] < 0.5f * kBurstNever) b.x = min(b.x, t[k] + s * length(at[k] - c));
    }
    for (uint k = 0u; k < 4u; ++k) {
        uint l = (k + 1u) & 3u;
        if (open[k] && open[l]) b.x = min(b.x, burstTriangleUpdate(c, at[k], t[k], at[l], t[l], s));
    }
    return b;
}

// A ghost entry: the mean of its sources (one cell across an edge; corners average), as the
// flow's scalars.
vec4 burstGhostValue(GhostEntry e) {
    vec4 sum = vec4(0.0f);
    for (uint k = 0u; k < e.count; ++k) sum += loadBurst(int(loadGhostSource(e.first + k).cell));
    return sum / float(e.count);
}

// Starts the front in cell i: where its film is thinner than the rupture thickness
// (kSeedRupture, at the push's time), or near a poke (kSeedPoint, at the poke's time plus the
// straight distance over the speed: exact for a front this young). It started here where the
// arrival time it returns is earlier than the record's.
vec4 burstSeed(BurstPush p, int i) {
    vec4 b = loadBurst(i), film = loadFilm(i);
    if (b.w != 0.0f) return b;
    float start = kBurstNever;
    if (p.mode == kSeedRupture && film.z < p.rupture_nm) start = p.time;
    if (p.mode == kSeedPoint) {
        float d = length(vec3(loadCellPosition(i)) - vec3(p.origin));
        if (d <= p.seed_radius) start = p.origin.w + d / rimSpeed(p, film);
    }
    b.x = min(b.x, start);
    return b;
}

// The give pass of interior cell (x, y): once the front has passed it, the film it held (the
// first time) and the rim it holds go in equal shares (z, nm x its area) to its neighbours
// that still hold film; with none left (fronts meeting, the last of the film) the rim stays
// here, a droplet. Where the rim sheds (a share gravity.w of the cells, by their own random
// number), a droplet keeps kDropletShare of it. This happens once, in the sub-step the front
// passes (w turns 1: its film went into the rim).
vec4 burstGive(BurstPush p, int patch_id, int x, int y) {
    int i = fluidIndex(p.n, patch_id, x, y);
    vec4 b = loadBurst(i);
    b.z = 0.0f;
    if (b.x > p.time || b.w != 0.0f) return b; // film still here, or swept before (what it holds is a droplet)
    float area = loadCellPosition(i).w;
    float held = (b.y + max(loadFilm(i).z, 0.0f)) * area; // x N^2: film volume
    b.w = 1.0f;
    uint open = 0u;
    for (uint k = 0u; k < 4u; ++k) {
        int j = burstNeighbour(p.n, patch_id, x, y, k);
        if (j >= 0 && loadBurst(j).x > p.time) open += 1u;
    }
    float kept = open == 0u ? held : burstRandom(uint(i)) < p.gravity.w ? kDropletShare * held : 0.0f;
    b.y = kept / area;
    b.z = open > 0u ? (held - kept) / float(open) : 0.0f;
    return b;
}

// The take pass of interior cell (x, y) that still holds film: the shares its passed
// neighbours gave, as thickness over its own area.
vec4 burstTake(BurstPush p, int patch_id, int x, int y) {
    int i = fluidIndex(p.n, patch_id, x, y);
    vec4 b = loadBurst(i);
    if (b.x <= p.time) return b;
    float gained = 0.0f;
    for (uint k = 0u; k < 4u; ++k) {
        int j = burstNeighbour(p.n, patch_id, x, y, k);
        if (j < 0) continue;
        vec4 other = loadBurst(j);
        if (other.x <= p.time) gained += other.z;
    }
    b.y += gained / loadCellPosition(i).w;
    return b;
}

// What the film's shader reads of cell i (any cell, ghosts included) while the film bursts:
// velocity, the thickness with the rim's liquid added, and the front's signed distance in
// scene units (> 0: film left), kBurstDrawCells cells at most either way.
vec4 burstDrawn(BurstPush p, int i) {
    vec4 film = loadFilm(i), b = loadBurst(i);
    float limit = kBurstDrawCells * sqrt(max(loadCellPosition(i).w, 0.0f)) / float(p.n);
    float d = b.x >= 0.5f * kBurstNever ? limit : clamp((b.x - p.time) * rimSpeed(p, film), -limit, limit);
    return vec4(film.x, film.y, film.z + b.y, d);
}

// The droplet interior cell i holds (world centre, radius in scene units; radius 0: none): the
// liquid left behind the front, thrown off the film's plane when the front passed, at 5-15% of
// the rim's speed to one side or the other, then falling.
vec4 burstDroplet(BurstPush p, int i) {
    vec4 b = loadBurst(i);
    if (b.w == 0.0f || b.y <= 0.0f) return vec4(0.0f);
    vec4 at = loadCellPosition(i);
    float volume = b.y * (1e-9f / p.metres_per_unit) * at.w / float(p.n * p.n); // scene units^3
    float radius = pow(volume * (3.0f / (4.0f * 3.14159265f)), 1.0f / 3.0f);
    float age = max(p.time - b.x, 0.0f);
    float side = burstRandom(uint(i) + 0x9e3779b9u);
    float kick = (side < 0.5f ? -1.0f : 1.0f) * (0.05f + 0.2f * abs(side - 0.5f)) * rimSpeed(p, loadFilm(i));
    vec3 centre = vec3(at) + vec3(loadCellNormal(i)) * (kick * age) + vec3(p.gravity) * (0.5f * age * age);
    return vec4(centre, radius);
}

#endif // BUBBLE_COMMON_BURST_KERNELS_H
