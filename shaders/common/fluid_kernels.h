// The kernels of one time step, shared verbatim by the GLSL passes and the C++ reference. Each
// function does the work of one cell (or one ghost entry) so both sides run the same
// arithmetic; they take the pass's push constants as parameters and read through
// fluid_access.h. Operators are in flux form (laplacian.h).
#ifndef BUBBLE_COMMON_FLUID_KERNELS_H
#define BUBBLE_COMMON_FLUID_KERNELS_H
#include "fluid.h"
#include "fluid_access.h"
#include "laplacian.h"

// ---- ghost cells --------------------------------------------------------------------------

// A ghost cell of the plane at `offset` (statePlaneOffset): the mean of its sources, their
// first two components turned into the ghost's frame where the plane starts with the velocity.
vec4 ghostValue(GhostEntry e, int offset, bool velocity) {
    vec4 sum = vec4(0.0f);
    for (uint k = 0u; k < e.count; ++k) {
        GhostSource s = loadGhostSource(e.first + k);
        vec4 v = loadState(int(s.cell) + offset);
        vec2 uv = velocity ? applyTransform(s.transform, vec2(v.x, v.y)) : vec2(v.x, v.y);
        sum += vec4(uv.x, uv.y, v.z, v.w);
    }
    return sum / float(e.count);
}

float ghostScalar(GhostEntry e) {
    float sum = 0.0f;
    for (uint k = 0u; k < e.count; ++k) sum += loadPressure(int(loadGhostSource(e.first + k).cell));
    return sum / float(e.count);
}

// One Jacobi sweep of implicit diffusion (I + c A) x = b of cell i of the state plane at
// `offset`, per component, c = kappa dt N^2 / sqrt(g), from x and (A x) there and the cell's
// stencil, with b from loadStateB (kappa 0: x = b, exactly).
vec4 diffuseJacobiFrom(uint n, vec4 kappa_dt, int i, int offset, vec4 x, vec4 form, vec4 stencil) {
    vec4 c = kappa_dt * (float(n) * float(n) / loadCellPosition(i).w);
    float d = 1.0f / stencil.w;
    return (loadStateB(i + offset) + c * (d * x - form)) / (1.0f + c * d);
}

vec4 diffuseJacobi(uint n, vec4 kappa_dt, int i, int offset) {
    return diffuseJacobiFrom(n, kappa_dt, i, offset, loadState(i + offset), stateLaplacianForm(n, i, offset), loadStencil(i));
}

// The same sweep with Chebyshev acceleration: omega (J(x_k) - x_k-1) + x_k-1, x_k-1 from
// loadStateC (omega = 1: the plain Jacobi sweep).
vec4 diffuseChebyshevFrom(uint n, vec4 kappa_dt, float omega, int i, int offset, vec4 x, vec4 form, vec4 stencil) {
    vec4 jacobi = diffuseJacobiFrom(n, kappa_dt, i, offset, x, form, stencil);
    if (omega == 1.0f) return jacobi;
    vec4 older = loadStateC(i + offset);
    return omega * (jacobi - older) + older;
}

vec4 diffuseChebyshev(uint n, vec4 kappa_dt, float omega, int i, int offset) {
    return diffuseChebyshevFrom(n, kappa_dt, omega, i, offset, loadState(i + offset), stateLaplacianForm(n, i, offset), loadStencil(i));
}


// ---- forces -------------------------------------------------------------------------------

// Contravariant components of a world vector's tangential part: u^a = g^ab (w . P_b).
vec2 raiseIndex(int i, vec3 w) {
    vec4 inv = loadCellInverseMetric(i);
    float w1 = dot(w, vec3(loadCellTangentU(i))), w2 = dot(w, vec3(loadCellTangentV(i)));
    return vec2(inv.x * w1 + inv.y * w2, inv.y * w1 + inv.z * w2);
}

// The stirring splats' force per unit mass at cell i (contravariant).
vec2 splatForce(FluidPush pc, int i) {
    vec3 position = vec3(loadCellPosition(i));
    vec2 force = vec2(0.0f);
    for (uint k = 0u; k < splatCount(pc); ++k) {
        uint film = uint(pc.splat_force[k].w); // the film it stirs + 1; 0: all
        if (film != 0u && loadCellFilm(i) + 1u != film) continue;
        vec3 d = position - vec3(pc.splat_pos[k]);
        float r = pc.splat_pos[k].w;
        float w = exp(-dot(d, d) / (r * r));
        force += raiseIndex(i, vec3(pc.splat_force[k]) * w);
    }
    return force;
}

// State s of cell i after the step's forces (Stam's model).
vec4 addForces(FluidPush pc, vec4 s, int i) {
    vec2 force = splatForce(pc, i);
    // Thicker film is heavier: pulled along gravity against thinner (a buoyancy force, not a
    // pure gradient, so the projection does not remove it).
    if (pc.h_reference > 0.0f) {
        float excess = (s.z - pc.h_reference) / pc.h_reference;
        force += raiseIndex(i, vec3(pc.gravity) * (pc.gravity.w * pc.buoyancy * excess));
    }
    return vec4(s.x + pc.dt * force.x, s.y + pc.dt * force.y, s.z, s.w);
}

// ---- advection ----------------------------------------------------------------------------

// The four cells a bilinear sample at parameter point p of `pid` mixes (p within the ghost
// band): the first one's index and the weights along x and y.
struct BilinearCells {
    int first;
    vec2 t;
};

BilinearCells bilinearCells(uint n, int pid, vec2 p) {
    float fn = float(n);
    if (isNan(p.x) || isNan(p.y)) p = vec2(0.5f); // a NaN trace must not index memory
    vec2 g = clamp(p * fn - vec2(0.5f), vec2(-1.0f), vec2(fn));
    vec2 g0 = min(floor(g), vec2(fn - 1.0f));
    BilinearCells c;
    c.first = fluidIndex(n, pid, int(g0.x), int(g0.y));
    c.t = g - g0;
    return c;
}

// Bilinear sample of the state plane at `offset` at parameter point p of `pid`.
vec4 sampleState(uint n, int pid, vec2 p, int offset) {
    BilinearCells c = bilinearCells(n, pid, p);
    int i = c.first + offset;
    int s = fluidStride(n);
    return mix(mix(loadState(i), loadState(i + 1), c.t.x), mix(loadState(i + s), loadState(i + s + 1), c.t.x), c.t.y);
}

// Where parameter point p of `pid` lies once the atlas is followed: the patch to sample, the
// point in its frame, and the transform that took it there (its vector components come back by
// the inverse).
struct PatchPoint {
    int source;
    vec2 p;
    uint code;
    bool crossed;
};

PatchPoint locateAcrossPatches(uint n, int pid, vec2 p) {
    float band = 0.5f / float(n);
    vec2 outside = max(max(-p, p - vec2(1.0f)), vec2(0.0f));
    // Where to sample: this patch (within its ghost band, or clamped to it at a wall), or the
    // neighbour across the edge crossed (the axis with the larger excursion) in the
    // neighbour's frame. One sample either way: CPU drivers run both sides of a branch.
    PatchPoint at;
    at.source = pid;
    at.code = 0u;
    at.crossed = false;
    if (!(max(outside.x, outside.y) <= band)) {
        int edge = outside.x >= outside.y ? (p.x < 0.0f ? 3 : 1) : (p.y < 0.0f ? 0 : 2);
        uint packed = loadPatchEdges(pid)[edge];
        uint neighbour = packed & 0xfffffu;
        if (neighbour != kEdgeBoundary) {
            at.crossed = true;
            at.code = packed >> 20u;
            at.source = int(neighbour) - 1;
            p = applyTransform(at.code, p) + transformOffset(at.code);
        }
    }
    at.p = clamp(p, vec2(-band), vec2(1.0f + band));
    return at;
}

// The state plane at `offset` at a located point; the velocity's components carried back into
// this patch's frame where the plane starts with the velocity.
vec4 sampleAt(uint n, PatchPoint at, int offset, bool velocity) {
    vec4 v = sampleState(n, at.source, at.p, offset);
    vec2 uv = velocity && at.crossed ? applyTransformInverse(at.code, vec2(v.x, v.y)) : vec2(v.x, v.y);
    return vec4(uv.x, uv.y, v.z, v.w);
}

// Semi-Lagrangian: trace back from the cell centre along the velocity (midpoint rule), and
// where that lands. Every plane is then sampled there (sampleAt).
PatchPoint advectionSource(uint n, float dt, int pid, int x, int y) {
    int i = fluidIndex(n, pid, x, y);
    vec4 here = loadState(i);
    vec2 p = (vec2(float(x), float(y)) + vec2(0.5f)) / float(n);
    vec2 mid = p - 0.5f * dt * vec2(here.x, here.y);
    vec4 at_mid = sampleAt(n, locateAcrossPatches(n, pid, mid), 0, true);
    vec2 back = p - dt * vec2(at_mid.x, at_mid.y);
    return locateAcrossPatches(n, pid, back);
}

// The range of the state plane at `offset` over the four cells a sample at `at` mixes, the
// velocity's components in this patch's frame.
struct StateRange {
    vec4 lo;
    vec4 hi;
};

StateRange stateRangeAt(uint n, PatchPoint at, int offset, bool velocity) {
    BilinearCells c = bilinearCells(n, at.source, at.p);
    int s = fluidStride(n);
    StateRange r;
    r.lo = vec4(3.0e38f);
    r.hi = vec4(-3.0e38f);
    for (int k = 0; k < 4; ++k) {
        vec4 v = loadState(c.first + offset + (k & 1) + (k >> 1) * s);
        if (velocity && at.crossed) {
            vec2 uv = applyTransformInverse(at.code, vec2(v.x, v.y));
            v = vec4(uv.x, uv.y, v.z, v.w);
        }
        r.lo = min(r.lo, v);
        r.hi = max(r.hi, v);
    }
    return r;
}

// MacCormack's correction of a semi-Lagrangian step from the original STATE: with hat = its
// forward step (in STATE_B) and tilde = hat stepped back (in STATE_C), take
// hat + (original - tilde) / 2, limited to the range of the original's cells at the departure
// point `at` (Selle et al. 2008), so it makes no new extrema: thickness never undershoots and
// bands stay sharp.
vec4 maccormackCorrect(uint n, PatchPoint at, int i, int offset, bool velocity) {
    StateRange r = stateRangeAt(n, at, offset, velocity);
    return clamp(loadStateB(i + offset) + 0.5f * (loadState(i + offset) - loadStateC(i + offset)), r.lo, r.hi);
}

// ---- projection ---------------------------------------------------------------------------

// Face flux sqrt(g) u^a through a face of metric factor `face` (the face array's y), from the
// two cells' mean; on the left (u) or bottom (v) face of cell i.
float faceFluxOf(float face, float minus, float plus) { return face * 0.5f * (minus + plus); }
float faceFluxU(int i) { return faceFluxOf(loadFaceU(i).y, loadState(i - 1).x, loadState(i).x); }
float faceFluxV(int i, int s) { return faceFluxOf(loadFaceV(i).y, loadState(i - s).y, loadState(i).y); }

// Outward sum of face fluxes of cell i (N / sqrt(g) times this is the divergence).
float netFlux(uint n, int i) {
    int s = fluidStride(n);
    return faceFluxU(i + 1) - faceFluxU(i) + faceFluxV(i + s, s) - faceFluxV(i, s);
}

// The flux of the gradient of a scalar through the left (u) face of a cell, consistent with its
// form (laplacian.h): F = a11 (f - l) + 1/2 (a12 Dv) at the face's two end corners, from the
// values at the cell (f), left of it (l), below and above them (b, bl, t, tl) and the stencils of
// the cell (c) and of the one above it (top). Through the bottom (v) face the same with a22, the
// values right of the cell (r, br) and the stencil of its right neighbour. For the pressure and
// the film's surfactant with the multigrid's operator, the height with the grid's stencil.
float operatorFluxUOf(float f, float l, float b, float bl, float t, float tl, vec4 c, vec4 top) {
    float dv_bottom = 0.5f * ((l - bl) + (f - b));
    float dv_top = 0.5f * ((tl - l) + (t - f));
    return c.x * (f - l) + 0.5f * (c.z * dv_bottom + top.z * dv_top);
}
float operatorFluxVOf(float f, float b, float l, float bl, float r, float br, vec4 c, vec4 right) {
    float du_left = 0.5f * ((b - bl) + (f - l));
    float du_right = 0.5f * ((br - b) + (r - f));
    return c.y * (f - b) + 0.5f * (c.z * du_left + right.z * du_right);
}

// The height, whose gradient through a face (with the grid's own stencil) is the film's gravity.
float loadCellHeight(int i) { return loadCellInverseMetric(i).w; }

// The pressure solve's first guess from the last two solves (linear in time: 2 p - p_previous;
// exact in float, whatever the rounding mode of 2 p).
float extrapolatedPressure(float p, float previous) { return 2.0f * p - previous; }

// The film's gravity per face: its velocity loses w grad(g H), w = dt h_f / (h_f + c) with
// h_f the mean of the face's two cells and H the height (film_kernels.h).
float filmFaceWeight(FilmConstants f, float h_minus, float h_plus) {
    float h = max(0.5f * (h_minus + h_plus), 0.0f);
    return f.dt * f.gravity * h / max(h + f.friction_nm, 1e-3f);
}

// What the projection's face fluxes read around a cell: the state, pressure and height at the
// cell and its eight neighbours, [3 (dy + 1) + dx + 1]; the operator's and the grid's stencils
// of the cell and of its right, top and top-right neighbours; the metric factors of its left,
// right, bottom and top faces. A column pass loads each once for all its cells (fluid/columns.h).
struct ProjectionAround {
    vec4 state[9];
    float pressure[9];
    float height[9];
    vec4 op[4];
    vec4 coef[4];
    vec4 faces;
};

ProjectionAround projectionAround(uint n, int i) {
    int s = fluidStride(n);
    ProjectionAround a;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            int j = i + dy * s + dx, k = 3 * (dy + 1) + dx + 1;
            a.state[k] = loadState(j);
            a.pressure[k] = loadPressure(j);
            a.height[k] = loadCellHeight(j);
        }
    int corners[4] = {i, i + 1, i + s, i + s + 1};
    for (int k = 0; k < 4; ++k) {
        a.op[k] = loadOperator(corners[k]);
        a.coef[k] = loadStencil(corners[k]);
    }
    a.faces = vec4(loadFaceU(i).y, loadFaceU(i + 1).y, loadFaceV(i).y, loadFaceV(i + s).y);
    return a;
}

// A scalar's fluxes through the cell's left, right, bottom and top faces (operatorFlux*Of).
vec4 aroundFluxes(const float v[9], const vec4 st[4]) {
    return vec4(operatorFluxUOf(v[4], v[3], v[1], v[0], v[7], v[6], st[0], st[2]),
                operatorFluxUOf(v[5], v[4], v[2], v[1], v[8], v[7], st[1], st[3]),
                operatorFluxVOf(v[4], v[1], v[3], v[0], v[5], v[2], st[0], st[1]),
                operatorFluxVOf(v[7], v[4], v[6], v[3], v[8], v[5], st[2], st[3]));
}

// The face fluxes of the velocity through those faces (faceFluxOf), and their net outward sum.
vec4 aroundFaceFluxes(BUBBLE_IN(ProjectionAround) a) {
    return vec4(faceFluxOf(a.faces.x, a.state[3].x, a.state[4].x), faceFluxOf(a.faces.y, a.state[4].x, a.state[5].x),
                faceFluxOf(a.faces.z, a.state[1].y, a.state[4].y), faceFluxOf(a.faces.w, a.state[4].y, a.state[7].y));
}
float aroundNetFlux(BUBBLE_IN(ProjectionAround) a) {
    vec4 flux = aroundFaceFluxes(a);
    return flux.y - flux.x + flux.w - flux.z;
}

// The film's gravity through the four faces (gravityFlux*).
vec4 aroundGravityFluxes(FilmConstants f, BUBBLE_IN(ProjectionAround) a) {
    vec4 height = aroundFluxes(a.height, a.coef);
    return vec4(filmFaceWeight(f, a.state[3].z, a.state[4].z) * height.x, filmFaceWeight(f, a.state[4].z, a.state[5].z) * height.y,
                filmFaceWeight(f, a.state[1].z, a.state[4].z) * height.z, filmFaceWeight(f, a.state[4].z, a.state[7].z) * height.w);
}

// The velocities on the four faces of a cell (left, right, bottom, top) after the projection:
// each face flux loses N times the operator's flux of the pressure; for the film (its solve
// gave the pressure as the surfactant's change), of the surfactant and of gravity's potential
// too (film_kernels.h).
vec4 projectedFaceVelocitiesOf(uint n, bool film, FilmConstants f, BUBBLE_IN(ProjectionAround) a) {
    vec4 flux = aroundFluxes(a.pressure, a.op);
    if (film) {
        float surfactant[9];
        for (int k = 0; k < 9; ++k) surfactant[k] = a.state[k].w;
        flux += aroundFluxes(surfactant, a.op) + aroundGravityFluxes(f, a);
    }
    return (aroundFaceFluxes(a) - float(n) * flux) / a.faces;
}

vec4 projectedFaceVelocities(uint n, int i, bool film, FilmConstants f) {
    return projectedFaceVelocitiesOf(n, film, f, projectionAround(n, i));
}

// Velocity after the projection: the cell takes the mean of its two faces' velocities per
// component.
vec4 subtractGradient(uint n, int pid, int x, int y) {
    int i = fluidIndex(n, pid, x, y);
    FilmConstants none;
    none.gravity = 0.0f;
    vec4 faces = projectedFaceVelocities(n, i, false, none);
    vec4 here = loadState(i);
    return vec4(0.5f * (faces.x + faces.y), 0.5f * (faces.z + faces.w), here.z, here.w);
}

// Divergence of the projected face fluxes: N / sqrt(g) * their net outward flux.
float projectedDivergence(uint n, int i, bool film, FilmConstants f) {
    int s = fluidStride(n);
    vec4 faces = projectedFaceVelocities(n, i, film, f);
    float net = faces.y * loadFaceU(i + 1).y - faces.x * loadFaceU(i).y + faces.w * loadFaceV(i + s).y - faces.z * loadFaceV(i).y;
    return float(n) * net / loadCellPosition(i).w;
}

// ---- drainage -----------------------------------------------------------------------------

// Lubrication drainage: volume flux kappa h^2 (h (gravity . tangent) - l grad h) through each
// face. The first term drains the film along gravity (upwinded, h^3); the second, with the same
// mobility, is the stratification that holds the drained film up: the flux stops where
// grad ln h = gravity / l, an exponential profile of scale height l (FACE.w = a n l, fluid_grid),
// so thick film never gathers into a grid-scale spike at the lowest point. The update is
// conservative, what leaves one cell enters its neighbour, and capped at a quarter of the film
// of the cell it leaves in one step.
float limitedDrainFlux(uint n, float dt, float kappa, vec4 face, float h_minus, float h_plus) {
    float h_up = face.z > 0.0f ? h_minus : h_plus;
    float per_step = face.y / (float(n) * dt); // a cell's volume per unit thickness, per step
    // The stratification is explicit diffusion: where thick film would take it past its stable
    // limit (1/8 of a cell's film per step and face), the mobility of both terms is lowered
    // together. That slows the drainage there but keeps its balance, hence the profile it
    // settles to.
    float mobility = min(kappa * h_up * h_up, 0.125f * per_step / max(face.w, 1e-30f));
    float flux = mobility * (h_up * face.z - face.w * (h_plus - h_minus));
    float cap = 0.25f * (flux > 0.0f ? h_minus : h_plus) * per_step;
    return clamp(flux, -cap, cap);
}

float drainFluxU(uint n, float dt, float kappa, int i) {
    return limitedDrainFlux(n, dt, kappa, loadFaceU(i), loadState(i - 1).z, loadState(i).z);
}

float drainFluxV(uint n, float dt, float kappa, int i, int s) {
    return limitedDrainFlux(n, dt, kappa, loadFaceV(i), loadState(i - s).z, loadState(i).z);
}

float drainedThickness(uint n, float dt, float kappa, int i) {
    int s = fluidStride(n);
    float out_flux = drainFluxU(n, dt, kappa, i + 1) - drainFluxU(n, dt, kappa, i) + drainFluxV(n, dt, kappa, i + s, s) -
                     drainFluxV(n, dt, kappa, i, s);
    return max(loadState(i).z - dt * float(n) * out_flux / loadCellPosition(i).w, 0.0f);
}

// The end of the projection and the drainage in one pass (the drainage reads only thickness,
// which the projection leaves alone): projected velocity, drained thickness.
vec4 projectAndDrain(uint n, float dt, float kappa, int pid, int x, int y) {
    vec4 v = subtractGradient(n, pid, x, y);
    return vec4(v.x, v.y, drainedThickness(n, dt, kappa, fluidIndex(n, pid, x, y)), v.w);
}

#endif // BUBBLE_COMMON_FLUID_KERNELS_H
