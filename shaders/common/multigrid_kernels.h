// The pressure's multigrid V-cycle's level passes, shared by the GLSL passes and the C++
// reference; they read the iterate through loadIterate (fluid_access.h). The order of the
// passes is the V-cycle schedule's (fluid/multigrid_schedule.h).
//
// Damped Jacobi smooths (every cell reads only the last iterate, so the result does not
// depend on the order cells run in); the residual goes to the next coarser level as the sum
// over the cells each coarse cell holds (A and b are integrals over cells), and corrections
// come back bilinearly. A pass covers its level's interior cells and then its ghost entries: a ghost
// computes again what its sources get and takes their mean, so ghosts are current after
// every pass without a fill pass of their own (where a level's ghosts have a dispatch of their
// own, after its interior cells, they read that mean from what the sources got instead).
#ifndef BUBBLE_COMMON_MULTIGRID_KERNELS_H
#define BUBBLE_COMMON_MULTIGRID_KERNELS_H
#include "fluid.h"
#include "fluid_access.h"
#include "laplacian.h"

// What one invocation of a level pass writes: `target`, from `count` source cells (the
// target itself when `first` is kMultigridSelf, fluid.h).
struct MultigridItem {
    int target;
    uint first;
    uint count;
};

// A level pass runs (x, y, patch) over n columns and multigridRows(n) rows per patch (fluid.h).
MultigridItem multigridItem(MultigridPush m, uint x, uint y, uint p) {
    MultigridItem item;
    item.target = -1;
    item.first = kMultigridSelf;
    item.count = 0u;
    if (x >= m.n || p >= m.patches) return item;
    if (y < m.n) {
        item.target = int(m.base) + fluidIndex(m.n, int(p), int(x), int(y));
        item.count = 1u;
    } else {
        uint k = (y - m.n) * m.n + x, ring = 4u * m.n + 4u;
        if (k < ring) {
            GhostEntry e = loadGhostEntry(m.ghost_first + p * ring + k);
            item.target = int(e.ghost);
            item.first = e.first;
            item.count = e.count;
        }
    }
    return item;
}

int multigridSource(MultigridItem item, uint s) {
    return item.first == kMultigridSelf ? item.target : int(loadGhostSource(item.first + s).cell);
}

// (a / b, a % b) for a >= 0, b > 0. GLSL divides through a float reciprocal, corrected by
// one either way (exact while a / b is far below 2^24): CPU drivers divide integers lane by
// lane.
ivec2 quotientRemainder(int a, int b) {
#ifdef __cplusplus
    return ivec2(a / b, a % b);
#else
    int q = int(float(a) / float(b));
    q += int((q + 1) * b <= a) - int(q * b > a);
    return ivec2(q, a - q * b);
#endif
}

// (patch, x, y) of the interior cell at index i of a level.
ivec3 multigridCoords(uint n, uint base, int i) {
    ivec2 patch_cell = quotientRemainder(i - int(base), fluidCellsPerPatch(n));
    ivec2 row_column = quotientRemainder(patch_cell.y, fluidStride(n));
    return ivec3(patch_cell.x, row_column.y - 1, row_column.x - 1);
}

// b - A x at cell i, A the operator's (fluid.h): its stencil's form plus the diagonal term c.w
// (c the cell's operator), from x and the form there.
float multigridResidualOf(float rhs, float form, vec4 c, float x) { return rhs - form - c.w * x; }
float multigridResidual(uint n, int i) { return multigridResidualOf(loadRhs(i), laplacianForm(n, i, 0), loadOperator(i), loadIterate(i)); }
// The diagonal of the operator's stencil form at a cell (laplacian.h's coefficient of f_i), from
// the operators of the cell and of its right, top and top-right neighbours.
float operatorStencilDiagonal(vec4 c, vec4 right, vec4 top, vec4 top_right) {
    return c.x + right.x + c.y + top.y + 0.5f * (c.z - right.z - top.z + top_right.z);
}
// The Jacobi diagonal of a cell for weight omega: A_ii, raised where the row's off-diagonal
// sum would let omega D^-1 A reach 2 (Gershgorin: omega (A_ii + sum |A_ij|) / d <= 1.9), so
// the smoother contracts on rows strongly skewed patches give (corners at high-valence
// vertices), and leaves every other row as it is. Returns 1 / d (0 for a cell with no
// neighbours, which keeps its value).
float multigridInverseDiagonalOf(float omega, vec4 c, vec4 right, vec4 top, vec4 top_right) {
    float diagonal = operatorStencilDiagonal(c, right, top, top_right) + c.w;
    if (!(diagonal > 0.0f)) return 0.0f;
    float off = c.x + right.x + c.y + top.y + 0.5f * (abs(c.z) + abs(right.z) + abs(top.z) + abs(top_right.z));
    return 1.0f / max(diagonal, (diagonal + off) * (omega / 1.9f));
}
float multigridInverseDiagonal(uint n, float omega, int i) {
    int s = fluidStride(n);
    return multigridInverseDiagonalOf(omega, loadOperator(i), loadOperator(i + 1), loadOperator(i + s), loadOperator(i + s + 1));
}
// One damped Jacobi update of cell i from its residual.
float multigridSmoothFrom(uint n, float omega, int i, float residual) {
    return loadIterate(i) + omega * residual * multigridInverseDiagonal(n, omega, i);
}
float multigridSmooth(uint n, float omega, int i) { return multigridSmoothFrom(n, omega, i, multigridResidual(n, i)); }
// The coarsest level's solve: damped Jacobi sweeps accelerated by Chebyshev semi-iteration
// (Golub and Varga), x_k+1 = w_k+1 (J(x_k) - x_k-1) + x_k-1; the schedule holds the weights
// (fluid/multigrid_schedule.cpp).
float chebyshevStep(float weight, float jacobi, float older) { return weight * (jacobi - older) + older; }

// Levels need not halve exactly: a coarser level has ceil(n / 2) cells a side, and a fine
// cell belongs to the coarse cell that holds its centre, coarse X for fine x when
// 2 X n_fine <= (2 x + 1) n_coarse < 2 (X + 1) n_fine: x in 2X - 1 .. 2X + 1 (two of them when n
// halves exactly). ownedFineRange gives those of one axis, [first, last], solved from the
// condition rather than tested candidate by candidate (CPU drivers would compute the residuals
// of all nine candidates).
ivec2 ownedFineRange(uint n_coarse, uint n_fine, int coarse) {
    int nc = int(n_coarse), nf = int(n_fine);
    int low = 2 * coarse * nf - nc;            // (2 x + 1) nc >= 2 X nf
    int high = 2 * (coarse + 1) * nf - 1 - nc; // (2 x + 1) nc < 2 (X + 1) nf
    int first = low <= 0 ? 0 : quotientRemainder(low + 2 * nc - 1, 2 * nc).x;
    return ivec2(first, min(quotientRemainder(high, 2 * nc).x, nf - 1));
}

// The residual of the finer level (other_n, other_base) summed over the cells coarse cell c holds.
float restrictedResidual(MultigridPush m, int c) {
    ivec3 q = multigridCoords(m.n, m.base, c);
    ivec2 xs = ownedFineRange(m.n, m.other_n, q.y), ys = ownedFineRange(m.n, m.other_n, q.z);
    float sum = 0.0f;
    for (int y = ys.x; y <= ys.y; ++y)
        for (int x = xs.x; x <= xs.y; ++x)
            sum += multigridResidual(m.other_n, int(m.other_base) + fluidIndex(m.other_n, q.x, x, y));
    return sum;
}

// The coarser level's correction (other_n, other_base) at fine cell j: bilinear between the
// four coarse cell centres around j's centre (ghosts at the rim).
float prolongedCorrection(MultigridPush m, int j) {
    ivec3 q = multigridCoords(m.n, m.base, j);
    float scale = float(m.other_n) / float(m.n);
    vec2 at = (vec2(float(q.y), float(q.z)) + vec2(0.5f)) * scale - vec2(0.5f); // coarse cell coordinates
    vec2 corner = floor(at);
    vec2 t = at - corner;
    int c = int(m.other_base) + fluidIndex(m.other_n, q.x, int(corner.x), int(corner.y));
    int s = fluidStride(m.other_n);
    return mix(mix(loadIterate(c), loadIterate(c + 1), t.x), mix(loadIterate(c + s), loadIterate(c + s + 1), t.x), t.y);
}

// The aggregate levels (fluid.h's kAggregate*): a field of aggregate level a's header.
uint aggregateField(uint a, uint field) { return loadAggregateWord(kAggregateHeader * a + field); }
float aggregateValue(uint a, uint entry) { return uintBitsToFloat(loadAggregateWord(aggregateField(a, kAggregateValues) + entry)); }

// The first aggregate level's correction at cell c of the patches' coarsest level (m that
// level's push): P's row there.
float aggregateCorrection(MultigridPush m, int c) {
    uint start = aggregateField(0u, kAggregateProlongStart) + uint(c) - m.base;
    float sum = 0.0f;
    for (uint k = loadAggregateWord(start); k < loadAggregateWord(start + 1u); k += 2u)
        sum += uintBitsToFloat(loadAggregateWord(k + 1u)) * loadIterate(int(loadAggregateWord(k)));
    return sum;
}

// d (A x)_i / d x_j of the operator at cell i of a level of n cells a side, j its neighbour at
// `position` (0 the cell itself, then laplacianOf's order), the diagonal term included.
float stencilWeight(uint n, int i, uint position) {
    int s = fluidStride(n);
    float f[9];
    for (uint k = 0u; k < 9u; ++k) f[k] = k == position ? 1.0f : 0.0f;
    vec4 c = loadOperator(i);
    float weight = laplacianOf(f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7], f[8], c, loadOperator(i + 1),
                               loadOperator(i + s), loadOperator(i + s + 1));
    return position == 0u ? weight + c.w : weight;
}

// Entry e of a table of aggregate level a from its terms (the table's terms from `start`): the
// level's P^T A P, or level 0's A P.
float aggregateGalerkinEntry(uint a, uint start, uint e) {
    uint fine_n = aggregateField(a, kAggregateFineN);
    uint first = loadAggregateWord(start + e), last = loadAggregateWord(start + e + 1u);
    float sum = 0.0f;
    for (uint t = first; t < last; t += 3u) {
        uint where = loadAggregateWord(t), position = loadAggregateWord(t + 1u);
        float weight = position == kAggregateEntryTerm ? uintBitsToFloat(loadAggregateWord(where))
                                                       : stencilWeight(fine_n, int(where), position);
        sum += uintBitsToFloat(loadAggregateWord(t + 2u)) * weight;
    }
    return sum;
}
// Entry e of the table a Galerkin pass of `kind` builds (kMultigridGalerkin or
// kMultigridGalerkinProduct), and how many it has.
uint aggregateGalerkinEntries(uint kind, uint a) {
    return aggregateField(a, kind == kMultigridGalerkin ? kAggregateEntries : kAggregateProductEntries);
}
void storeAggregateGalerkinEntry(uint kind, uint a, uint e) {
    bool product = kind == kMultigridGalerkinProduct;
    float value = aggregateGalerkinEntry(a, aggregateField(a, product ? kAggregateProductTermStart : kAggregateTermStart), e);
    storeAggregateWord(aggregateField(a, product ? kAggregateProductValues : kAggregateValues) + e, floatBitsToUint(value));
}

// Row r of aggregate level a against the iterate: b - A x (x), and its Jacobi diagonal for
// weight omega (y), raised by the same Gershgorin rule as a patch level's
// (multigridInverseDiagonalOf): 1 / d, 0 for a row with no diagonal. One pass over the row.
vec2 aggregateResidualAndInverseDiagonal(uint a, uint r, float omega) {
    uint row_start = aggregateField(a, kAggregateRowStart), columns = aggregateField(a, kAggregateColumns);
    uint diagonal_entry = loadAggregateWord(aggregateField(a, kAggregateDiagonal) + r);
    float sum = 0.0f, absolute = 0.0f, diagonal = 0.0f;
    for (uint e = loadAggregateWord(row_start + r); e < loadAggregateWord(row_start + r + 1u); ++e) {
        float value = aggregateValue(a, e);
        sum += value * loadIterate(int(loadAggregateWord(columns + e)));
        absolute += abs(value);
        if (e == diagonal_entry) diagonal = value;
    }
    float residual = loadRhs(int(aggregateField(a, kAggregateBase) + r)) - sum;
    if (!(diagonal > 0.0f)) return vec2(residual, 0.0f);
    return vec2(residual, 1.0f / max(diagonal, absolute * (omega / 1.9f)));
}

// What a pass of `kind` writes to row r of aggregate level a: a damped Jacobi sweep, or the
// restriction of the patches' coarsest level's residual (other_n cells a side) by P^T, stored
// as right-hand side, and the first sweep from zero.
float aggregateRowValue(uint kind, MultigridPush m, uint a, uint r) {
    int unknown = int(aggregateField(a, kAggregateBase) + r);
    if (kind == kMultigridSmooth) {
        vec2 residual = aggregateResidualAndInverseDiagonal(a, r, m.omega);
        return loadIterate(unknown) + m.omega * residual.x * residual.y;
    }
    uint child_start = aggregateField(a, kAggregateChildStart);
    float sum = 0.0f;
    for (uint k = loadAggregateWord(child_start + r); k < loadAggregateWord(child_start + r + 1u); k += 2u)
        sum += uintBitsToFloat(loadAggregateWord(k + 1u)) * multigridResidual(m.other_n, int(loadAggregateWord(k)));
    float inverse_diagonal = aggregateResidualAndInverseDiagonal(a, r, m.omega).y; // before the store: it reads the right-hand side
    storeRhs(unknown, sum);
    return m.omega * sum * inverse_diagonal;
}

// What a level pass of `kind` computes at source cell c of an item (a restriction also
// stores the residual there as the level's right-hand side). The GLSL passes give `kind` as a
// constant, so only its branch is compiled: CPU drivers run both sides of a branch they cannot
// prove uniform.
float multigridSourceValue(uint kind, MultigridPush m, MultigridItem item, int c) {
    if (kind == kMultigridSmooth) return multigridSmooth(m.n, m.omega, c);
    if (kind == kMultigridRestrict) {
        float r = restrictedResidual(m, c);
        if (item.first == kMultigridSelf) storeRhs(c, r);
        return m.omega * r * multigridInverseDiagonal(m.n, m.omega, c);
    }
    if (kind == kMultigridProlongAggregate) return loadIterate(c) + aggregateCorrection(m, c);
    return loadIterate(c) + prolongedCorrection(m, c);
}

// What a level pass writes to an item's target: the mean over its sources.
float multigridItemValue(uint kind, MultigridPush m, MultigridItem item) {
    float sum = 0.0f;
    for (uint s = 0u; s < item.count; ++s) sum += multigridSourceValue(kind, m, item, multigridSource(item, s));
    return sum / float(item.count);
}

#endif // BUBBLE_COMMON_MULTIGRID_KERNELS_H
