// The chemomechanical film (docs film-physics.md, after Huang et al. 2020), shared by the GLSL
// passes and the C++ reference like fluid_kernels.h. State plane 0 holds (u^1, u^2, h, G):
// velocity, thickness in nm and surfactant in mol/m^2. A step:
//   1. advect u, h and G (fluid_kernels.h); the stirring, then the air's drag folded in:
//      b = (h u* + c u_air) / (h + c), c = dt k_air / rho (filmForces);
//   2. the implicit surfactant solve: with a = dt 2 RT / (rho (h + c)) (the Marangoni
//      coefficient) and gravity g_t = -grad(g H) (H the height), u_new = b - a grad G_new -
//      w grad(g H), w = dt h / (h + c), and the compression G_new = G* (1 - dt div u_new) give,
//      for x = G_new - G*,
//          x / (dt G*) - div(a grad x) = -div(b - a grad G* - w grad(g H)),
//      screened Poisson, symmetric positive definite: the pressure's multigrid solves it with
//      its operator (fluid.h) built from these coefficients on every level (filmOperator,
//      filmCoefficientsRestricted) and the right-hand side of filmRhs;
//   3. u_new from its face fluxes, G_new = G* + x, h_new = h* G_new / G* (filmUpdate), so the
//      film thins where it stretches and G / h is kept.
// Areas here are integrals over cells as in laplacian.h: the equation is multiplied by a cell's
// area sqrt(g) / N^2.
#ifndef BUBBLE_COMMON_FILM_KERNELS_H
#define BUBBLE_COMMON_FILM_KERNELS_H
#include "fluid_kernels.h"
#include "multigrid_kernels.h"

// ---- ambient air flow ---------------------------------------------------------------------

// The ambient air's velocity at cell i at `time` (contravariant): n x grad psi of the stream
// function psi = sum_k a_k sin(k_k . x + w_k t + phi_k) over the plane waves of SolverControl,
// so it is divergence-free on the surface and evolves as the waves drift apart in phase.
vec2 airVelocity(FilmConstants f, float time, int i) {
    if (!(f.air_speed > 0.0f)) return vec2(0.0f);
    vec3 x = vec3(loadCellPosition(i));
    vec3 grad = vec3(0.0f);
    for (uint k = 0u; k < uint(BUBBLE_AIR_WAVES); ++k) {
        AirWave w = loadAirWave(k);
        grad += vec3(w.wave) * (w.rate.y * cos(dot(vec3(w.wave), x) + w.rate.x * time + w.wave.w));
    }
    vec3 normal = normalize(cross(vec3(loadCellTangentU(i)), vec3(loadCellTangentV(i))));
    return raiseIndex(i, cross(normal, grad));
}

// ---- explicit forces and the air's drag ---------------------------------------------------

// State s of cell i after the stirring, its velocity then replaced by
// b = (h u* + c u_air) / (h + c): the implicit solve's right-hand side velocity. Gravity acts in
// the solve, on the faces, as the gradient of a potential (aroundGravityFluxes): so the film can come
// to rest where it balances the Marangoni term, with no circulation left by the grid.
vec4 filmForces(FluidPush pc, FilmConstants f, vec4 s, int i) {
    vec2 u = vec2(s.x, s.y) + pc.dt * splatForce(pc, i);
    float h = max(s.z, 0.0f);
    vec2 b = (h * u + f.friction_nm * airVelocity(f, pc.time, i)) / max(h + f.friction_nm, 1e-3f);
    return vec4(b.x, b.y, s.z, s.w);
}

// The step's forces on the advected state s of cell i, by the model the pass's mode names (1:
// Stam's, 2: the film's).
vec4 forcesOn(FluidPush pc, FilmConstants f, vec4 s, int i) {
    return passMode(pc) == 2u ? filmForces(pc, f, s, i) : addForces(pc, s, i);
}

// ---- the implicit surfactant solve --------------------------------------------------------

// a / s^2 of film thickness h nm (scene units): the Marangoni coefficient.
float filmMarangoni(FilmConstants f, float h) { return f.marangoni / max(max(h, 0.0f) + f.friction_nm, 1e-3f); }

// The compression term's coefficient of cell i: its area over dt G*.
float filmCompressibility(uint n, FilmConstants f, int i, float surfactant) {
    return loadCellPosition(i).w / (float(n) * float(n) * f.dt * max(surfactant, f.surfactant_floor));
}

// A cell's Marangoni coefficient on the operator's level: from the state on the grid (its
// ghosts filled), from the cell coefficients on coarser levels.
float filmCellMarangoni(FilmConstants f, bool grid_level, int i) {
    return grid_level ? filmMarangoni(f, loadState(i).z) : loadCellCoefficients(i).x;
}

// The operator's diagonal term at cell i, (x, y) on the level of m: the compression term of
// interior cells.
float filmDiagonal(MultigridPush m, FilmConstants f, int i, int x, int y) {
    if (!(x < int(m.n) && y < int(m.n))) return 0.0f;
    return m.level == 0u ? filmCompressibility(m.n, f, i, loadState(i).w) : loadCellCoefficients(i).y;
}

// The operator (fluid.h) at a cell of stencil c: the grid's stencil weighted by the Marangoni
// coefficient at each face (the mean of its two cells: this one and its left or bottom
// neighbour) and corner (of its four), and the diagonal term.
vec4 filmOperatorOf(vec4 c, float k, float k_left, float k_bottom, float k_corner, float diagonal) {
    return vec4(c.x * 0.5f * (k + k_left), c.y * 0.5f * (k + k_bottom), c.z * 0.25f * (k + k_left + k_bottom + k_corner),
                diagonal);
}

// The operator at cell (x, y), x and y in [0, n], of patch p on the level of m.
vec4 filmOperator(MultigridPush m, FilmConstants f, int p, int x, int y) {
    int s = fluidStride(m.n);
    int i = int(m.base) + fluidIndex(m.n, p, x, y);
    bool grid_level = m.level == 0u;
    return filmOperatorOf(loadStencil(i), filmCellMarangoni(f, grid_level, i), filmCellMarangoni(f, grid_level, i - 1),
                          filmCellMarangoni(f, grid_level, i - s), filmCellMarangoni(f, grid_level, i - s - 1),
                          filmDiagonal(m, f, i, x, y));
}

// What the grid's interior cell i contributes to coarser levels: its Marangoni coefficient and
// compression term.
vec4 filmCellCoefficients(uint n, FilmConstants f, int i) {
    vec4 s = loadState(i);
    return vec4(filmMarangoni(f, s.z), filmCompressibility(n, f, i, s.w), 0.0f, 0.0f);
}

// Coarse cell c of the level of m from the finer level's cells it holds: the mean Marangoni
// coefficient and the summed compression term (an integral over the cells, like A and b).
vec4 filmCoefficientsRestricted(MultigridPush m, int c) {
    ivec3 q = multigridCoords(m.n, m.base, c);
    ivec2 xs = ownedFineRange(m.n, m.other_n, q.y), ys = ownedFineRange(m.n, m.other_n, q.z);
    float marangoni = 0.0f, compression = 0.0f, count = 0.0f;
    for (int y = ys.x; y <= ys.y; ++y)
        for (int x = xs.x; x <= xs.y; ++x) {
            vec4 v = loadCellCoefficients(int(m.other_base) + fluidIndex(m.other_n, q.x, x, y));
            marangoni += v.x;
            compression += v.y;
            count += 1.0f;
        }
    return vec4(marangoni / max(count, 1.0f), compression, 0.0f, 0.0f);
}

// The same for a multigrid item (a ghost takes the mean over its sources).
vec4 filmCoefficientsItem(MultigridPush m, MultigridItem item) {
    vec4 sum = vec4(0.0f);
    for (uint s = 0u; s < item.count; ++s) sum += filmCoefficientsRestricted(m, multigridSource(item, s));
    return sum / float(item.count);
}

// The right-hand side at cell i: -(net flux of b - w grad(g H)) / N - (A G*)_i, A without its
// diagonal term (x); and the size of its three terms (y), which the solve's tolerance is
// relative to: near the balance they cancel, and a tolerance relative to what is left would
// chase rounding.
vec2 filmRhsOf(uint n, FilmConstants f, BUBBLE_IN(ProjectionAround) a) {
    vec4 w0 = a.state[0], w1 = a.state[1], w2 = a.state[2], w3 = a.state[3], w4 = a.state[4], w5 = a.state[5];
    vec4 w6 = a.state[6], w7 = a.state[7], w8 = a.state[8];
    float flow = aroundNetFlux(a) / float(n);
    float marangoni = laplacianOf(w4.w, w3.w, w5.w, w1.w, w7.w, w0.w, w2.w, w6.w, w8.w, a.op[0], a.op[1], a.op[2], a.op[3]);
    vec4 g = aroundGravityFluxes(f, a);
    float gravity = g.y - g.x + g.w - g.z;
    return vec2(-(flow - gravity + marangoni), abs(flow) + abs(gravity) + abs(marangoni));
}
vec2 filmRhs(uint n, FilmConstants f, int i) { return filmRhsOf(n, f, projectionAround(n, i)); }

// ---- the update ---------------------------------------------------------------------------

// Velocity from the face fluxes of u_new = b - a grad(G* + x) (x in the pressure), and the
// surfactant and thickness compressed together by G_new / G* = 1 - dt div u_new. That
// linearisation of exp(-dt div u) would go negative past dt div u = 1, which only a film far
// from any balance reaches (the ranges' extremes): the factor is held to [1/4, 4] a step, and
// the corrections of the step's last pass restore the totals.
vec4 filmUpdateOf(uint n, FilmConstants f, BUBBLE_IN(ProjectionAround) a) {
    vec4 faces = projectedFaceVelocitiesOf(n, true, f, a);
    vec4 here = a.state[4];
    float compression = here.w > f.surfactant_floor ? clamp((here.w + a.pressure[4]) / here.w, 0.25f, 4.0f) : 1.0f;
    return vec4(0.5f * (faces.x + faces.y), 0.5f * (faces.z + faces.w), max(here.z * compression, 0.0f),
                max(here.w * compression, 0.0f));
}
vec4 filmUpdate(uint n, FilmConstants f, int pid, int x, int y) { return filmUpdateOf(n, f, projectionAround(n, fluidIndex(n, pid, x, y))); }

#endif // BUBBLE_COMMON_FILM_KERNELS_H
