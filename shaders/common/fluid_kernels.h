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
    for (uint k = 0u; k < pc.splat_count; ++k) {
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

// Bilinear sample of the state plane at `offset` at parameter point p of `pid` (p within the
// ghost band).
vec4 sampleState(uint n, int pid, vec2 p, int offset) {
    float fn = float(n);
    if (!(p.x == p.x) || !(p.y == p.y)) p = vec2(0.5f); // a NaN trace must not index memory
    vec2 g = clamp(p * fn - vec2(0.5f), vec2(-1.0f), vec2(fn));
    vec2 g0 = min(floor(g), vec2(fn - 1.0f));
    vec2 t = g - g0;
    int x0 = int(g0.x), y0 = int(g0.y);
    int i = fluidIndex(n, pid, x0, y0) + offset;
    int s = fluidStride(n);
    return mix(mix(loadState(i), loadState(i + 1), t.x), mix(loadState(i + s), loadState(i + s + 1), t.x), t.y);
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

// MacCormack's correction of a semi-Lagrangian step: with hat = the forward step of the
// original STATE (in STATE_B) and tilde = hat stepped back (in STATE_C), take
// hat + (original - tilde) / 2, limited to the range of hat's 3 x 3 neighbourhood so it makes
// no new extrema (thickness never undershoots, bands stay sharp).
vec4 maccormackCorrect(uint n, int i) {
    int s = fluidStride(n);
    vec4 hat = loadStateB(i);
    vec4 lo = hat, hi = hat;
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            vec4 v = loadStateB(i + dy * s + dx);
            lo = min(lo, v);
            hi = max(hi, v);
        }
    return clamp(hat + 0.5f * (loadState(i) - loadStateC(i)), lo, hi);
}

// ---- projection ---------------------------------------------------------------------------

// Face flux sqrt(g) u^a on the left (u) or bottom (v) face of cell i, from the two cells' mean.
float faceFluxU(int i) { return loadFaceU(i).y * 0.5f * (loadState(i - 1).x + loadState(i).x); }
float faceFluxV(int i, int s) { return loadFaceV(i).y * 0.5f * (loadState(i - s).y + loadState(i).y); }

// Outward sum of face fluxes of cell i (N / sqrt(g) times this is the divergence).
float netFlux(uint n, int i) {
    int s = fluidStride(n);
    return faceFluxU(i + 1) - faceFluxU(i) + faceFluxV(i + s, s) - faceFluxV(i, s);
}

// The flux of the gradient of a scalar read by LOAD through the left (u) face of cell i with the
// stencil read by STENCIL, consistent with its form (laplacian.h): F = a11 (f_R - f_L) + 1/2
// (a12 Dv) at the face's two end corners; through the bottom (v) face the same with a22. For
// the pressure and the film's surfactant with the multigrid's operator, and the film's gravity.
#define BUBBLE_OPERATOR_FLUX(NAME_U, NAME_V, LOAD, STENCIL)                                                                 \
    float NAME_U(uint n, int i) {                                                                                        \
        int s = fluidStride(n);                                                                                          \
        float dv_bottom = 0.5f * ((LOAD(i - 1) - LOAD(i - s - 1)) + (LOAD(i) - LOAD(i - s)));                           \
        float dv_top = 0.5f * ((LOAD(i + s - 1) - LOAD(i - 1)) + (LOAD(i + s) - LOAD(i)));                              \
        return STENCIL(i).x * (LOAD(i) - LOAD(i - 1)) + 0.5f * (STENCIL(i).z * dv_bottom + STENCIL(i + s).z * dv_top); \
    }                                                                                                                    \
    float NAME_V(uint n, int i) {                                                                                        \
        int s = fluidStride(n);                                                                                          \
        float du_left = 0.5f * ((LOAD(i - s) - LOAD(i - s - 1)) + (LOAD(i) - LOAD(i - 1)));                             \
        float du_right = 0.5f * ((LOAD(i - s + 1) - LOAD(i - s)) + (LOAD(i + 1) - LOAD(i)));                            \
        return STENCIL(i).y * (LOAD(i) - LOAD(i - s)) + 0.5f * (STENCIL(i).z * du_left + STENCIL(i + 1).z * du_right); \
    }
BUBBLE_OPERATOR_FLUX(pressureFluxU, pressureFluxV, loadPressure, loadOperator)
BUBBLE_OPERATOR_FLUX(surfactantFluxU, surfactantFluxV, loadStateSurfactant, loadOperator)
// The gradient of height through a face with the grid's own stencil (the film's gravity).
float loadCellHeight(int i) { return loadCellInverseMetric(i).w; }
BUBBLE_OPERATOR_FLUX(heightFluxU, heightFluxV, loadCellHeight, loadStencil)
#undef BUBBLE_OPERATOR_FLUX

// The pressure solve's first guess from the last two solves (linear in time: 2 p - p_previous;
// exact in float, whatever the rounding mode of 2 p).
float extrapolatedPressure(float p, float previous) { return 2.0f * p - previous; }

// The film's gravity per face: its velocity loses w grad(g H), w = dt h_f / (h_f + c) with
// h_f the mean of the face's two cells and H the height (film_kernels.h). Through the left (u)
// and bottom (v) faces of cell i.
float filmFaceWeight(FilmConstants f, float h_minus, float h_plus) {
    float h = max(0.5f * (h_minus + h_plus), 0.0f);
    return f.dt * f.gravity * h / max(h + f.friction_nm, 1e-3f);
}
float gravityFluxU(uint n, FilmConstants f, int i) { return filmFaceWeight(f, loadState(i - 1).z, loadState(i).z) * heightFluxU(n, i); }
float gravityFluxV(uint n, FilmConstants f, int i) {
    return filmFaceWeight(f, loadState(i - fluidStride(n)).z, loadState(i).z) * heightFluxV(n, i);
}

// The velocities on the four faces of cell i (left, right, bottom, top) after the projection:
// each face flux loses N times the operator's flux of the pressure; for the film (its solve
// gave the pressure as the surfactant's change), of the surfactant and of gravity's potential
// too (film_kernels.h).
vec4 projectedFaceVelocities(uint n, int i, bool film, FilmConstants f) {
    int s = fluidStride(n);
    float fn = float(n);
    float fl = pressureFluxU(n, i), fr = pressureFluxU(n, i + 1), fb = pressureFluxV(n, i), ft = pressureFluxV(n, i + s);
    if (film) {
        fl += surfactantFluxU(n, i) + gravityFluxU(n, f, i);
        fr += surfactantFluxU(n, i + 1) + gravityFluxU(n, f, i + 1);
        fb += surfactantFluxV(n, i) + gravityFluxV(n, f, i);
        ft += surfactantFluxV(n, i + s) + gravityFluxV(n, f, i + s);
    }
    return vec4((faceFluxU(i) - fn * fl) / loadFaceU(i).y, (faceFluxU(i + 1) - fn * fr) / loadFaceU(i + 1).y,
                (faceFluxV(i, s) - fn * fb) / loadFaceV(i).y, (faceFluxV(i + s, s) - fn * ft) / loadFaceV(i + s).y);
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
