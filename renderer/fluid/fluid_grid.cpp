#include "fluid/fluid_grid.h"

#include "base/parallel_for.h"
#include "fluid/cpu_solver.h"
#include "scene/setting_ranges.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bubble {

uint32_t packTransform(const FrameTransform& t) {
    auto bits = [](int v) { return uint32_t(v + 1) & 3u; };
    return bits(t.m[0].x) | bits(t.m[0].y) << 2 | bits(t.m[1].x) << 4 | bits(t.m[1].y) << 6 | bits(t.t.x) << 8 |
           bits(t.t.y) << 10;
}

size_t FluidGrid::geometryBytes() const {
    return (cell_pos.size() + cell_inv.size() + cell_pu.size() + cell_pv.size() + face_u.size() + face_v.size()) *
               sizeof(glm::vec4) +
           coef.size() * sizeof(glm::vec4) + edges.size() * sizeof(glm::uvec4) +
           ghosts.size() * sizeof(gpu::GhostEntry) + sources.size() * sizeof(gpu::GhostSource);
}

namespace {

constexpr double kStratificationFraction = 0.5;

struct Metric {
    double sqrt_g, inv11, inv12, inv22;
};

Metric metricOf(const LimitPoint& p) {
    const double g11 = glm::dot(p.du, p.du), g12 = glm::dot(p.du, p.dv), g22 = glm::dot(p.dv, p.dv);
    const double det = g11 * g22 - g12 * g12;
    if (!(det > 0)) throw std::runtime_error("fluid grid: the limit surface is degenerate (parallel tangents)");
    return {std::sqrt(det), g22 / det, -g12 / det, g11 / det};
}

// sqrt(g) g^{a b} (gravity . P_b): the drainage direction's a-component through a face.
double drainComponent(const LimitPoint& p, const Metric& m, glm::dvec3 gravity, int a) {
    const double g1 = glm::dot(gravity, p.du), g2 = glm::dot(gravity, p.dv);
    return m.sqrt_g * (a == 0 ? m.inv11 * g1 + m.inv12 * g2 : m.inv12 * g1 + m.inv22 * g2);
}

const glm::imat2x2 kMirrorU(glm::ivec2(-1, 0), glm::ivec2(0, 1)); // negates u^1
const glm::imat2x2 kMirrorV(glm::ivec2(1, 0), glm::ivec2(0, -1));

// A level's sqrt(g) g^11 at the centre of each cell's left face and sqrt(g) g^22 at its bottom
// face's, by the cell's index, before walls and shared edges: what a coarser level's face
// samples read where they fall on these faces.
struct FaceSamples {
    uint32_t n = 0;
    std::vector<double> u, v;
};

// One level's geometry: metric and stencil coefficients of an n x n grid per patch (g.n and
// g.patches set). face_samples: points along each face whose flux coefficients are averaged (a
// coarse level takes as many as the finest level has faces there, so its fluxes stand for the
// fine ones). With `finest`, those samples are read from the finest level's faces where they
// are its face centres to the bit (face_samples a power of two times n the finest's n), else
// evaluated; with `samples`, this level's are kept.
void buildLevelGeometry(FluidGrid& g, const SubdivisionSurface& surface, glm::dvec3 gravity_direction, int face_samples = 1,
                        const FaceSamples* finest = nullptr, FaceSamples* samples = nullptr) {
    const uint32_t n = g.n;
    g.gravity_direction = glm::normalize(gravity_direction);
    const size_t cells = g.cellCount();
    g.cell_pos.assign(cells, glm::vec4(0));
    g.cell_inv.assign(cells, glm::vec4(0));
    g.cell_pu.assign(cells, glm::vec4(0));
    g.cell_pv.assign(cells, glm::vec4(0));
    g.face_u.assign(cells, glm::vec4(0));
    g.face_v.assign(cells, glm::vec4(0));
    std::vector<float> corner(cells, 0.0f);
    const PatchAtlas& atlas = surface.atlas;
    const double h = 1.0 / n;
    const int r = face_samples;
    const bool read_finest = finest && (r & (r - 1)) == 0 && finest->n == n * uint32_t(r);
    if (samples) *samples = {n, std::vector<double>(cells, 0.0), std::vector<double>(cells, 0.0)};
    auto fineIndex = [&](int p, int x, int y) { return size_t(gpu::fluidIndex(finest->n, p, x, y)); };

    // Geometry per patch, on all cores.
    std::vector<double> patch_area(g.patches, 0.0);
    auto fillPatch = [&](int p) {
        for (int y = -1; y <= int(n); ++y)
            for (int x = -1; x <= int(n); ++x) {
                const uint32_t i = g.index(p, x, y);
                const bool interior = x >= 0 && y >= 0 && x < int(n) && y < int(n);
                if (interior) {
                    const LimitPoint c = surface.limit.evaluate(p, (x + 0.5) * h, (y + 0.5) * h);
                    const Metric m = metricOf(c);
                    g.cell_pos[i] = glm::vec4(glm::vec3(c.position), float(m.sqrt_g));
                    g.cell_inv[i] = glm::vec4(float(m.inv11), float(m.inv12), float(m.inv22), 0.0f);
                    g.cell_pu[i] = glm::vec4(glm::vec3(c.du), 0.0f);
                    g.cell_pv[i] = glm::vec4(glm::vec3(c.dv), 0.0f);
                    patch_area[p] += m.sqrt_g * h * h;
                }
                if (x >= 0 && x <= int(n) && y >= 0 && y < int(n)) { // left face of cell (x, y)
                    const LimitPoint f = surface.limit.evaluate(p, x * h, (y + 0.5) * h);
                    const Metric m = metricOf(f);
                    const bool wall = (x == 0 && atlas.edges[p][3].boundary()) || (x == int(n) && atlas.edges[p][1].boundary());
                    double flux = 0;
                    for (int k = 0; k < face_samples; ++k) {
                        double sample; // its point is (x, y + (k + 0.5) / r) h, as the finest level's face centre
                        if (face_samples == 1) sample = m.sqrt_g * m.inv11;
                        else if (read_finest) sample = finest->u[fineIndex(p, x * r, y * r + k)];
                        else {
                            const Metric mk = metricOf(surface.limit.evaluate(p, x * h, (y + (k + 0.5) / face_samples) * h));
                            sample = mk.sqrt_g * mk.inv11;
                        }
                        flux += sample / face_samples;
                    }
                    if (samples) samples->u[i] = flux;
                    g.face_u[i] = glm::vec4(wall ? 0.0f : float(flux), float(m.sqrt_g),
                                            wall ? 0.0f : float(drainComponent(f, m, g.gravity_direction, 0)), 0.0f);
                }
                if (y >= 0 && y <= int(n) && x >= 0 && x < int(n)) { // bottom face
                    const LimitPoint f = surface.limit.evaluate(p, (x + 0.5) * h, y * h);
                    const Metric m = metricOf(f);
                    const bool wall = (y == 0 && atlas.edges[p][0].boundary()) || (y == int(n) && atlas.edges[p][2].boundary());
                    double flux = 0;
                    for (int k = 0; k < face_samples; ++k) {
                        double sample;
                        if (face_samples == 1) sample = m.sqrt_g * m.inv22;
                        else if (read_finest) sample = finest->v[fineIndex(p, x * r + k, y * r)];
                        else {
                            const Metric mk = metricOf(surface.limit.evaluate(p, (x + (k + 0.5) / face_samples) * h, y * h));
                            sample = mk.sqrt_g * mk.inv22;
                        }
                        flux += sample / face_samples;
                    }
                    if (samples) samples->v[i] = flux;
                    g.face_v[i] = glm::vec4(wall ? 0.0f : float(flux), float(m.sqrt_g),
                                            wall ? 0.0f : float(drainComponent(f, m, g.gravity_direction, 1)), 0.0f);
                }
                if (x > 0 && x < int(n) && y > 0 && y < int(n)) { // bottom-left corner
                    // Only inside the patch: on its perimeter the two patches' frames would each
                    // weigh the mixed term their own way, and the operator would lose symmetry.
                    const LimitPoint c = surface.limit.evaluate(p, x * h, y * h);
                    const Metric m = metricOf(c);
                    corner[i] = float(m.sqrt_g * m.inv12);
                }
            }
    };
    parallelFor(g.patches, [&](size_t p) { fillPatch(int(p)); });
    for (double a : patch_area) g.area += a;

    // A face on a patch edge is computed by both patches (Gregory end caps are only nearly
    // tangent-continuous): make both use one value, so fluxes cancel exactly and the operator
    // stays symmetric. Flux coefficients are odd under the change of outward direction.
    auto faceAt = [&](int p, int k, int s) -> glm::vec4& {
        const int N = int(n);
        switch (k) {
        case 0: return g.face_v[g.index(p, s, 0)];
        case 1: return g.face_u[g.index(p, N, s)];
        case 2: return g.face_v[g.index(p, N - 1 - s, N)];
        default: return g.face_u[g.index(p, 0, N - 1 - s)];
        }
    };
    auto outwardSign = [](int k) { return (k == 1 || k == 2) ? 1.0f : -1.0f; };
    for (int p = 0; p < int(g.patches); ++p)
        for (int k = 0; k < 4; ++k) {
            const PatchEdge& e = atlas.edges[p][k];
            if (e.boundary() || std::pair{e.neighbour, e.neighbour_edge} < std::pair{p, k}) continue;
            for (int t = 0; t < int(n); ++t) {
                glm::vec4& a = faceAt(p, k, t);
                glm::vec4& b = faceAt(e.neighbour, e.neighbour_edge, int(n) - 1 - t);
                const float coefficient = 0.5f * (a.x + b.x), sqrt_g = 0.5f * (a.y + b.y);
                const float outward = 0.5f * (a.z * outwardSign(k) - b.z * outwardSign(e.neighbour_edge));
                a = glm::vec4(coefficient, sqrt_g, outward * outwardSign(k), 0.0f);
                b = glm::vec4(coefficient, sqrt_g, -outward * outwardSign(e.neighbour_edge), 0.0f);
            }
        }

    // Keep the discrete form positive semi-definite. A corner's mixed term a12 Du Dv draws on
    // the face terms around it: each u-face gives each of its two corners a quarter of its
    // a11 (df)^2, so the corner holds at least a11_min Du^2 / 2 (and a22_min Dv^2 / 2), and
    // the three together cannot go negative while a12^2 <= a11_min a22_min. The continuous
    // metric has a11 a22 - a12^2 = 1, a margin that shrinks with the patch's corner angle (15%
    // of a11 a22 at valence 16, 4% at 32), less than the faces around a corner of a coarse
    // level may vary: without the limit the form could turn indefinite there.
    const uint32_t s = g.stride();
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 1; y < int(n); ++y)
            for (int x = 1; x < int(n); ++x) {
                const uint32_t i = g.index(int(p), x, y);
                const float a11 = std::min(g.face_u[i].x, g.face_u[i - s].x), a22 = std::min(g.face_v[i].x, g.face_v[i - 1].x);
                const float bound = std::sqrt(std::max(a11, 0.0f) * std::max(a22, 0.0f));
                corner[i] = std::clamp(corner[i], -bound, bound);
            }
    g.coef.assign(cells, glm::vec4(0));
    for (uint32_t i = 0; i < cells; ++i) g.coef[i] = glm::vec4(g.face_u[i].x, g.face_v[i].x, corner[i], 0.0f);
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < int(n); ++y)
            for (int x = 0; x < int(n); ++x) {
                const uint32_t i = g.index(int(p), x, y);
                const float diagonal = g.face_u[i].x + g.face_u[i + 1].x + g.face_v[i].x + g.face_v[i + s].x +
                                       0.5f * (corner[i] - corner[i + 1] - corner[i + s] + corner[i + s + 1]);
                g.coef[i].w = diagonal > 0.0f ? 1.0f / diagonal : 0.0f; // 0: a cell with no neighbours
            }
}

// One level's topology: the patches' edges and the ghost gather table of an n x n grid per
// patch, from the atlas alone.
void buildLevelTopology(FluidGrid& g, const PatchAtlas& atlas, uint32_t n) {
    g.n = n;
    g.patches = uint32_t(atlas.edges.size());
    const double h = 1.0 / n;
    // Edges for the advection's traces.
    g.edges.resize(g.patches);
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int k = 0; k < 4; ++k) {
            const PatchEdge& e = atlas.edges[p][k];
            g.edges[p][k] = e.boundary() ? 0u : (uint32_t(e.neighbour + 1) | packTransform(e.to_neighbour) << 20);
        }

    // Ghost gather table. Edge ghosts copy one cell (the lattice maps onto itself), or mirror
    // the interior cell across a wall; corner ghosts average as the vertex allows.
    std::vector<std::vector<gpu::GhostSource>> edge_sources(g.cellCount());
    auto edgeGhost = [&](int p, int x, int y, int k) {
        const PatchEdge& e = atlas.edges[p][k];
        std::vector<gpu::GhostSource> out;
        if (e.boundary()) {
            const int sx = std::clamp(x, 0, int(n) - 1), sy = std::clamp(y, 0, int(n) - 1);
            FrameTransform mirror;
            mirror.m = (k == 1 || k == 3) ? kMirrorU : kMirrorV;
            out.push_back({g.index(p, sx, sy), packTransform(mirror)});
        } else {
            const glm::dvec2 c = e.to_neighbour.point(glm::dvec2((x + 0.5) * h, (y + 0.5) * h));
            const int qx = int(std::floor(c.x * n)), qy = int(std::floor(c.y * n));
            if (qx < 0 || qy < 0 || qx >= int(n) || qy >= int(n)) throw std::logic_error("ghost maps outside its neighbour");
            out.push_back({g.index(e.neighbour, qx, qy), packTransform(e.to_neighbour.inverse())});
        }
        return out;
    };
    for (uint32_t p = 0; p < g.patches; ++p) {
        const int N = int(n);
        for (int t = 0; t < N; ++t) {
            const int coords[4][2] = {{t, -1}, {N, t}, {t, N}, {-1, t}};
            for (int k = 0; k < 4; ++k)
                edge_sources[g.index(int(p), coords[k][0], coords[k][1])] = edgeGhost(int(p), coords[k][0], coords[k][1], k);
        }
    }
    auto cornerCell = [&](int q, int k) { // the cell of patch q touching its corner k
        const int N = int(n) - 1;
        const int xy[4][2] = {{0, 0}, {N, 0}, {N, N}, {0, N}};
        return g.index(q, xy[k][0], xy[k][1]);
    };
    for (uint32_t p = 0; p < g.patches; ++p) {
        const int N = int(n);
        const int ghost_xy[4][2] = {{-1, -1}, {N, -1}, {N, N}, {-1, N}};
        // The two edge ghosts beside each corner ghost.
        const int beside[4][2][2] = {{{0, -1}, {-1, 0}}, {{N - 1, -1}, {N, 0}}, {{N - 1, N}, {N, N - 1}}, {{0, N}, {-1, N - 1}}};
        for (int k = 0; k < 4; ++k) {
            const PatchCorner& c = atlas.corners[p][k];
            std::vector<gpu::GhostSource> src;
            if (!c.boundary && c.valence >= 4) {
                // The patches not beside this one, reached along the shorter way round; their
                // frames relate to ours through the composed edge transforms.
                const int v = c.valence;
                for (int j = 2; j <= v - 2; ++j) {
                    FrameTransform to_q; // ours -> ring[j]'s
                    if (j <= v / 2) {
                        for (int s = 0; s < j; ++s) {
                            const auto [rp, rk] = c.ring[size_t(s)];
                            to_q = to_q.then(atlas.edges[rp][rk].to_neighbour);
                        }
                    } else {
                        for (int s = v; s > j; --s) {
                            const auto [rp, rk] = c.ring[size_t(s % v)];
                            to_q = to_q.then(atlas.edges[rp][(rk + 3) % 4].to_neighbour);
                        }
                    }
                    const auto [q, qk] = c.ring[size_t(j)];
                    src.push_back({cornerCell(q, qk), packTransform(to_q.inverse())});
                }
            } else {
                // Valence 3 and boundary vertices: the mean of the two edge ghosts beside it.
                for (const auto& b : beside[k]) {
                    const auto& e = edge_sources[g.index(int(p), b[0], b[1])];
                    src.insert(src.end(), e.begin(), e.end());
                }
            }
            edge_sources[g.index(int(p), ghost_xy[k][0], ghost_xy[k][1])] = src;
        }
    }
    for (uint32_t i = 0; i < edge_sources.size(); ++i) {
        if (edge_sources[i].empty()) continue;
        g.ghosts.push_back({i, uint32_t(g.sources.size()), uint32_t(edge_sources[i].size()), 0});
        g.sources.insert(g.sources.end(), edge_sources[i].begin(), edge_sources[i].end());
    }
    // The multigrid passes find a patch's ghosts by position: 4n + 4 per patch, in patch order.
    if (g.ghosts.size() != g.ghostCount()) throw std::logic_error("fluid grid: incomplete ghost ring");
}

// An aggregate level below a patches' coarsest level of more cells than this, one unknown a
// patch: the Chebyshev solve of that level (2 x 2 cells a patch) needed sweeps that grow with the
// patch count (the 7942-patch sphere took the V-cycle to its cap), where the cube's 6 and the
// bubble's 54 patches need none. A further level of blocks of patches, constant over each
// block, took the 1056-patch sphere from 8 V-cycles to 20: the one a patch is the coarsest.
constexpr size_t kAggregateAboveCells = 1024;

// One aggregate level's tables, before they are laid out as words (fluid.h's kAggregate*).
struct AggregateTables {
    uint32_t rows = 0, fine_n = 0;
    std::vector<uint32_t> row_start{0}, columns, diagonal, child_start{0}, children, term_start{0}, terms;
    std::vector<uint32_t> product_term_start, product_terms, prolong_start, prolong; // level 0's
};

using Terms = std::map<uint32_t, std::vector<uint32_t>>; // per column (or patch): the terms of its entry

// Rows coupled by their terms as CSR tables (sorted columns, the diagonal always present).
void fillEntries(AggregateTables& t, uint32_t base, const std::vector<Terms>& rows) {
    for (uint32_t r = 0; r < t.rows; ++r) {
        Terms row = rows[r];
        row[base + r]; // the diagonal, terms or not
        for (const auto& [column, terms] : row) {
            if (column == base + r) t.diagonal.push_back(uint32_t(t.columns.size()));
            t.columns.push_back(column);
            t.terms.insert(t.terms.end(), terms.begin(), terms.end());
            t.term_start.push_back(uint32_t(t.terms.size()));
        }
        t.row_start.push_back(uint32_t(t.columns.size()));
    }
}

uint32_t floatWord(float x) { return gpu::floatBitsToUint(x); }
void addTerm(std::vector<uint32_t>& terms, uint32_t where, uint32_t position, float fraction) {
    terms.insert(terms.end(), {where, position, floatWord(fraction)});
}

// Where aggregate level 0's A P values lie: its first table, after the headers.
constexpr uint32_t kProductValuesAt = gpu::kAggregateHeader * BUBBLE_FLUID_MAX_LEVELS;

// Aggregate level 0: one unknown a patch, P as prolongedCorrection from `single` (the topology of
// a level of one cell a patch side, for its ghosts) to the patches' coarsest level, whose stencils
// reach their ghosts (the means of their sources). A P first (per cell and patch), then P^T (A P).
AggregateTables patchAggregates(const FluidGrid& g, const FluidGrid& single, uint32_t base) {
    const GridLevel& level = g.levels.back();
    const int n = int(level.n), s = n + 2;
    const uint32_t cells_per_patch = uint32_t(gpu::fluidCellsPerPatch(level.n)), slots = g.patches * cells_per_patch;
    AggregateTables t;
    t.rows = g.patches;
    t.fine_n = level.n;
    auto ghostEntries = [](const FluidGrid& grid, size_t first, size_t count, uint32_t cell_base) {
        std::map<uint32_t, gpu::GhostEntry> entries; // by ghost cell, from cell_base
        for (size_t k = first; k < first + count; ++k) entries[grid.ghosts[k].ghost - cell_base] = grid.ghosts[k];
        return entries;
    };
    const auto fine_ghosts = ghostEntries(g, level.ghost_first, size_t(g.patches) * (4 * n + 4), level.base);
    const auto single_ghosts = ghostEntries(single, 0, single.ghostCount(), 0);
    // P's rows at the interior cells (from level.base), as prolongedCorrection weighs the single
    // level's cells around each one, its ghosts the means of their sources.
    std::vector<std::map<uint32_t, float>> p_rows(slots);
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                auto& row = p_rows[uint32_t(gpu::fluidIndex(level.n, int(p), x, y))];
                const glm::dvec2 at = (glm::dvec2(x, y) + 0.5) / double(n) - 0.5, corner = glm::floor(at), frac = at - corner;
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const float w = float((dx ? frac.x : 1 - frac.x) * (dy ? frac.y : 1 - frac.y));
                        const uint32_t c = uint32_t(gpu::fluidIndex(1, int(p), int(corner.x) + dx, int(corner.y) + dy));
                        const auto ghost = single_ghosts.find(c);
                        if (ghost == single_ghosts.end()) {
                            row[base + p] += w;
                            continue;
                        }
                        const gpu::GhostEntry& e = ghost->second;
                        for (uint32_t k = 0; k < e.count; ++k)
                            row[base + single.sources[e.first + k].cell / uint32_t(gpu::fluidCellsPerPatch(1))] += w / float(e.count);
                    }
            }
    // A cell's P row, or a ghost's: the mean of its sources'.
    auto pRow = [&](uint32_t slot) {
        const auto ghost = fine_ghosts.find(slot);
        if (ghost == fine_ghosts.end()) return p_rows[slot];
        std::map<uint32_t, float> row;
        const gpu::GhostEntry& e = ghost->second;
        for (uint32_t k = 0; k < e.count; ++k)
            for (const auto& [unknown, w] : p_rows[g.sources[e.first + k].cell - level.base]) row[unknown] += w / float(e.count);
        return row;
    };
    const int offsets[9] = {0, -1, 1, -s, s, -s - 1, -s + 1, s - 1, s + 1}; // laplacianOf's order
    // A P, entry by entry: per interior cell, its patches.
    std::vector<std::map<uint32_t, uint32_t>> product_entry(slots); // per cell: patch unknown -> entry
    t.product_term_start.push_back(0);
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const uint32_t slot = uint32_t(gpu::fluidIndex(level.n, int(p), x, y));
                Terms row;
                for (uint32_t position = 0; position < 9; ++position)
                    for (const auto& [unknown, w] : pRow(uint32_t(int(slot) + offsets[position])))
                        addTerm(row[unknown], level.base + slot, position, w);
                for (const auto& [unknown, terms] : row) {
                    product_entry[slot][unknown] = uint32_t(t.product_term_start.size() - 1);
                    t.product_terms.insert(t.product_terms.end(), terms.begin(), terms.end());
                    t.product_term_start.push_back(uint32_t(t.product_terms.size()));
                }
            }
    // P^T (A P) and P^T's rows (the children), and P's rows for the prolongation.
    std::vector<Terms> rows(g.patches);
    std::vector<std::vector<uint32_t>> children(g.patches);
    t.prolong_start.push_back(0);
    for (uint32_t slot = 0; slot < slots; ++slot) {
        for (const auto& [unknown, w] : p_rows[slot]) {
            t.prolong.insert(t.prolong.end(), {unknown, floatWord(w)});
            children[unknown - base].insert(children[unknown - base].end(), {level.base + slot, floatWord(w)});
            for (const auto& [column, entry] : product_entry[slot])
                addTerm(rows[unknown - base][column], kProductValuesAt + entry, gpu::kAggregateEntryTerm, w);
        }
        t.prolong_start.push_back(uint32_t(t.prolong.size()));
    }
    for (const auto& c : children) {
        t.children.insert(t.children.end(), c.begin(), c.end());
        t.child_start.push_back(uint32_t(t.children.size()));
    }
    fillEntries(t, base, rows);
    return t;
}

// The aggregate levels' tables as words (fluid.h), their values zero. The headers have room
// for every level, so a level's tables stay where they are as more follow.
void layOutAggregates(FluidGrid& g, std::vector<AggregateTables>& levels) {
    std::vector<uint32_t>& w = g.aggregates;
    w.assign(kProductValuesAt, 0u);
    auto table = [&](size_t a, uint32_t field, const std::vector<uint32_t>& words) {
        w[gpu::kAggregateHeader * a + field] = uint32_t(w.size());
        w.insert(w.end(), words.begin(), words.end());
    };
    // A table of offsets into the words that follow it (children, terms, P's rows).
    auto indexed = [&](size_t a, uint32_t field, const std::vector<uint32_t>& starts, const std::vector<uint32_t>& words) {
        if (starts.empty()) return;
        const uint32_t at = uint32_t(w.size());
        table(a, field, std::vector<uint32_t>(starts.size()));
        for (size_t k = 0; k < starts.size(); ++k) w[at + k] = uint32_t(w.size()) + starts[k];
        w.insert(w.end(), words.begin(), words.end());
    };
    for (size_t a = 0; a < levels.size(); ++a) {
        const AggregateTables& t = levels[a];
        const FluidGrid::AggregateLevel& level = g.aggregate_levels[a];
        if (a == 0) table(a, gpu::kAggregateProductValues, std::vector<uint32_t>(t.product_term_start.size() - 1, 0u));
        table(a, gpu::kAggregateRowStart, t.row_start);
        table(a, gpu::kAggregateColumns, t.columns);
        table(a, gpu::kAggregateValues, std::vector<uint32_t>(t.columns.size(), 0u));
        table(a, gpu::kAggregateDiagonal, t.diagonal);
        indexed(a, gpu::kAggregateChildStart, t.child_start, t.children);
        indexed(a, gpu::kAggregateTermStart, t.term_start, t.terms);
        indexed(a, gpu::kAggregateProductTermStart, t.product_term_start, t.product_terms);
        indexed(a, gpu::kAggregateProlongStart, t.prolong_start, t.prolong);
        uint32_t* header = &w[gpu::kAggregateHeader * a];
        header[gpu::kAggregateRows] = level.rows;
        header[gpu::kAggregateBase] = level.base;
        header[gpu::kAggregateFineN] = t.fine_n;
        header[gpu::kAggregateEntries] = level.entries;
        header[gpu::kAggregateProductEntries] = t.product_term_start.empty() ? 0u : uint32_t(t.product_term_start.size() - 1);
    }
}

// The aggregate level, where the patches' coarsest level is large (kAggregateAboveCells), with
// Stam's operator's entries.
void buildAggregateLevels(FluidGrid& g, const SubdivisionSurface& surface) {
    const GridLevel& coarsest = g.levels.back();
    if (size_t(g.patches) * coarsest.n * coarsest.n <= kAggregateAboveCells) return;
    FluidGrid single; // its ghosts: a level's topology alone
    buildLevelTopology(single, surface.atlas, 1);
    std::vector<AggregateTables> levels{patchAggregates(g, single, uint32_t(g.coef.size()))};
    g.aggregate_levels.push_back({levels[0].rows, uint32_t(g.coef.size()), uint32_t(levels[0].columns.size())});
    layOutAggregates(g, levels);
    if (g.aggregates[gpu::kAggregateProductValues] != kProductValuesAt) throw std::logic_error("aggregate tables: A P misplaced");
    buildAggregateOperators(g, g.laplacian_operator, g.aggregates);
}

} // namespace

std::vector<uint32_t> multigridLevelSides(uint32_t n) {
    // One cell a patch cannot stand for a patch at a vertex of high valence (a thin wedge):
    // from valence 16 on, its correction overshot and the V-cycle diverged; two cells converge
    // at valence 3 to 64 and cost the cube's flow no extra cycles.
    constexpr uint32_t kCoarsestCells = 2;
    std::vector<uint32_t> sides{n};
    while (sides.back() > kCoarsestCells) sides.push_back((sides.back() + 1) / 2);
    return sides;
}

namespace {

// Every level's topology: level 0, then the coarser levels' (multigridLevelSides), each level's
// ghost entries offset to its cells in the concatenated arrays.
void buildTopology(FluidGrid& g, const SubdivisionSurface& surface, uint32_t n) {
    buildLevelTopology(g, surface.atlas, n);
    g.levels = {{n, 0, 0}};
    const std::vector<uint32_t> sides = multigridLevelSides(n);
    uint32_t next_base = uint32_t(g.cellCount());
    for (size_t l = 1; l < sides.size(); ++l) {
        FluidGrid coarse;
        buildLevelTopology(coarse, surface.atlas, sides[l]);
        const GridLevel level{sides[l], next_base, uint32_t(g.ghosts.size())};
        g.levels.push_back(level);
        next_base += uint32_t(coarse.cellCount());
        const uint32_t first_source = uint32_t(g.sources.size());
        for (gpu::GhostEntry e : coarse.ghosts) {
            e.ghost += level.base;
            e.first += first_source;
            g.ghosts.push_back(e);
        }
        for (gpu::GhostSource src : coarse.sources) {
            src.cell += level.base;
            g.sources.push_back(src);
        }
    }
}

// Every level's geometry over the grid's topology, and what follows from it: heights, the
// drainage's scale, the operators, the coarsest solve's plan. The aggregate levels' tables are
// made the first time (from the topology); their operator entries each time.
void buildGeometry(FluidGrid& g, const SubdivisionSurface& surface, glm::dvec3 gravity_direction) {
    const uint32_t n = g.n;
    static_cast<FluidGeometry&>(g) = FluidGeometry{};
    FaceSamples finest;
    buildLevelGeometry(g, surface, gravity_direction, 1, nullptr, &finest);
    // The drainage's stratification (fluid_kernels.h): scale height a fraction of the film's
    // extent along gravity, so a drained film thins towards the top by e^(1/fraction) at rest.
    double low = INFINITY, high = -INFINITY;
    glm::dvec3 box_low(INFINITY), box_high(-INFINITY);
    for (uint32_t p = 0; p < g.patches; ++p)
        for (int y = 0; y < int(n); ++y)
            for (int x = 0; x < int(n); ++x) {
                const glm::dvec3 position(glm::vec3(g.cell_pos[g.index(int(p), x, y)]));
                const double z = glm::dot(position, g.gravity_direction);
                low = std::min(low, z), high = std::max(high, z);
                box_low = glm::min(box_low, position), box_high = glm::max(box_high, position);
            }
    const glm::dvec3 box = box_high - box_low;
    // Height against gravity in cell_inv.w, ghosts from their sources: the film's gravity
    // potential (film_kernels.h).
    for (size_t i = 0; i < g.cellCount(); ++i) g.cell_inv[i].w = -float(glm::dot(glm::dvec3(glm::vec3(g.cell_pos[i])), g.gravity_direction));
    for (size_t k = 0; k < g.ghostCount(); ++k) {
        const gpu::GhostEntry& e = g.ghosts[k];
        float sum = 0;
        for (uint32_t s = 0; s < e.count; ++s) sum += g.cell_inv[g.sources[e.first + s].cell].w;
        g.cell_inv[e.ghost].w = sum / float(e.count);
    }
    g.extent = std::max({box.x, box.y, box.z, 1e-6});
    g.box_low = box_low, g.box_high = box_high;
    g.stratification_length = kStratificationFraction * std::max(high - low, 1e-6);
    for (auto* faces : {&g.face_u, &g.face_v})
        for (glm::vec4& f : *faces) f.w = float(f.x * n * g.stratification_length);
    // The pressure's multigrid: the coarser levels' operators built afresh from the metric at
    // their own cells and faces.
    for (size_t l = 1; l < g.levels.size(); ++l) {
        FluidGrid coarse;
        coarse.n = g.levels[l].n;
        coarse.patches = g.patches;
        buildLevelGeometry(coarse, surface, gravity_direction, int((n + coarse.n - 1) / coarse.n), &finest);
        g.coef.insert(g.coef.end(), coarse.coef.begin(), coarse.coef.end());
    }
    // The coarsest level's Chebyshev sweeps: as many as leave a tenth of its error. On a
    // patches' level more would not help: at high valence an exact coarse solve overshoots (the
    // coarse operator is only rediscretised), and a tenth already takes 2048 patches from the
    // cycle cap to 2.4 cycles. The aggregate level's Galerkin operator solved to a thousandth
    // took the 1056-patch sphere no fewer cycles either (6.7 a step).
    g.laplacian_operator = g.coef;
    for (glm::vec4& c : g.laplacian_operator) c.w = 0.0f;
    if (g.aggregate_levels.empty()) buildAggregateLevels(g, surface);
    else buildAggregateOperators(g, g.laplacian_operator, g.aggregates);
    planCoarseSolve(g, FluidParams{}.smoother_weight, 0.1);
}

} // namespace

FluidGrid buildFluidGrid(const SubdivisionSurface& surface, uint32_t n, glm::dvec3 gravity_direction) {
    // One rule for the resolution everywhere: the flags', the scene key's and this one.
    if (const std::string problem = settingProblem(settingRange("resolution"), n); !problem.empty())
        throw std::invalid_argument("fluid resolution " + problem);
    FluidGrid g;
    buildTopology(g, surface, n);
    buildGeometry(g, surface, gravity_direction);
    return g;
}

void rebuildFluidGeometry(FluidGrid& grid, const SubdivisionSurface& surface) {
    if (uint32_t(surface.limit.patchCount()) != grid.patches)
        throw std::invalid_argument("rebuildFluidGeometry: the surface has another topology");
    buildGeometry(grid, surface, grid.gravity_direction);
}

} // namespace bubble
