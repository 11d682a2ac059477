#include "scene/base_mesh.h"

#include "scene/input_error.h"

#include <glm/gtx/norm.hpp>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace bubble {

std::vector<uint32_t> weldVertices(const std::vector<glm::dvec3>& positions, double tolerance,
                                   std::vector<glm::dvec3>& merged) {
    // Hash grid with cells of the tolerance: a match lies in this cell or a neighbour.
    const double cell = tolerance > 0 ? tolerance : 1e-300;
    auto key = [](int64_t x, int64_t y, int64_t z) {
        return uint64_t(x) * 73856093ull ^ uint64_t(y) * 19349663ull ^ uint64_t(z) * 83492791ull;
    };
    std::unordered_multimap<uint64_t, uint32_t> grid;
    grid.reserve(positions.size() * 2);
    std::vector<uint32_t> remap(positions.size());
    merged.clear();
    const double tol2 = tolerance * tolerance;
    for (size_t i = 0; i < positions.size(); ++i) {
        const glm::dvec3& p = positions[i];
        const int64_t cx = int64_t(std::floor(p.x / cell)), cy = int64_t(std::floor(p.y / cell)),
                      cz = int64_t(std::floor(p.z / cell));
        int64_t found = -1;
        for (int dx = -1; dx <= 1 && found < 0; ++dx)
            for (int dy = -1; dy <= 1 && found < 0; ++dy)
                for (int dz = -1; dz <= 1 && found < 0; ++dz) {
                    auto range = grid.equal_range(key(cx + dx, cy + dy, cz + dz));
                    for (auto it = range.first; it != range.second; ++it)
                        if (glm::distance2(merged[it->second], p) <= tol2) {
                            found = it->second;
                            break;
                        }
                }
        if (found < 0) {
            found = int64_t(merged.size());
            merged.push_back(p);
            grid.emplace(key(cx, cy, cz), uint32_t(found));
        }
        remap[i] = uint32_t(found);
    }
    return remap;
}

namespace {

uint64_t edgeKey(uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

struct Candidate {
    uint32_t t1, t2;
    std::vector<uint32_t> quad;
    double score; // lower is better: worst corner's distance from a right angle, radians
};

glm::dvec3 triangleNormal(const std::vector<glm::dvec3>& p, const std::vector<uint32_t>& t) {
    return glm::cross(p[t[1]] - p[t[0]], p[t[2]] - p[t[0]]);
}

// Quad from two triangles sharing the edge a-b: t1 = (a, b, c), t2 = (b, a, d) -> (a, d, b, c).
bool makeCandidate(const std::vector<glm::dvec3>& p, const std::vector<uint32_t>& t1, const std::vector<uint32_t>& t2,
                   uint32_t i1, uint32_t i2, Candidate& out) {
    for (int r = 0; r < 3; ++r) {
        const uint32_t a = t1[r], b = t1[(r + 1) % 3], c = t1[(r + 2) % 3];
        for (int s = 0; s < 3; ++s) {
            if (t2[s] != b || t2[(s + 1) % 3] != a) continue;
            const uint32_t d = t2[(s + 2) % 3];
            if (d == c) return false;
            const std::vector<uint32_t> quad = {a, d, b, c};
            const glm::dvec3 n1 = triangleNormal(p, t1), n2 = triangleNormal(p, t2);
            const double l1 = glm::length(n1), l2 = glm::length(n2);
            if (l1 == 0 || l2 == 0) return false;
            // Near-planar: the two halves within 40 degrees of each other.
            if (glm::dot(n1, n2) / (l1 * l2) < std::cos(40.0 * M_PI / 180.0)) return false;
            const glm::dvec3 n = n1 / l1 + n2 / l2;
            double worst = 0;
            for (int k = 0; k < 4; ++k) {
                const glm::dvec3 prev = p[quad[(k + 3) % 4]], here = p[quad[k]], next = p[quad[(k + 1) % 4]];
                const glm::dvec3 e0 = here - prev, e1 = next - here;
                if (glm::dot(glm::cross(e0, e1), n) <= 0) return false; // reflex or straight corner: not convex
                const double cosine = glm::dot(-e0, e1) / (glm::length(e0) * glm::length(e1));
                worst = std::max(worst, std::abs(std::acos(std::clamp(cosine, -1.0, 1.0)) - M_PI / 2));
            }
            out = {i1, i2, quad, worst};
            return true;
        }
    }
    return false;
}

} // namespace

std::vector<glm::dvec3> BaseMesh::positionsFrom(const std::vector<glm::dvec3>& soup_positions) const {
    std::vector<glm::dvec3> out(soup_vertex.size());
    for (size_t i = 0; i < out.size(); ++i) out[i] = soup_positions[soup_vertex[i]];
    return out;
}

BaseMesh buildBaseMesh(const PolygonSoup& soup, const std::string& name, const WeldOptions& options) {
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (const auto& p : soup.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double diagonal = glm::length(hi - lo);
    if (!(diagonal > 0)) throw InputError(name + ": the mesh has no extent (all vertices coincide)");
    // The flow and the GPU work in single precision: a mesh far smaller or larger than that
    // resolves, or far from the origin for its size, loses its shape.
    const double reach = std::max(glm::length(lo), glm::length(hi));
    if (!(diagonal >= 1e-4 && diagonal <= 1e5) || reach > 1e4 * diagonal) {
        char what[160];
        std::snprintf(what, sizeof what, "the mesh is %.3g scene units across and reaches %.3g from the origin", diagonal, reach);
        throw InputError(name + ": " + what + "; bubble takes meshes 1e-4 to 1e5 units across, within 1e4 sizes of the "
                                              "origin (scale or move it in the exporter)");
    }

    BaseMesh mesh;
    const std::vector<uint32_t> remap = weldVertices(soup.positions, options.relative_tolerance * diagonal, mesh.positions);
    mesh.soup_vertex.assign(mesh.positions.size(), UINT32_MAX);
    for (size_t i = 0; i < remap.size(); ++i)
        if (mesh.soup_vertex[remap[i]] == UINT32_MAX) mesh.soup_vertex[remap[i]] = uint32_t(i);

    std::vector<std::vector<uint32_t>> triangles; // pairable
    std::vector<std::vector<uint32_t>> kept;      // n-gons (and triangles) given whole
    std::vector<uint32_t> triangle_film, kept_film;
    auto filmOf = [&](size_t f) { return f < soup.face_film.size() ? soup.face_film[f] : 0u; };
    mesh.films = std::max<uint32_t>(1, uint32_t(soup.films.size()));
    for (size_t f = 0; f < soup.faces.size(); ++f) {
        std::vector<uint32_t> corners;
        for (uint32_t c : soup.faces[f].corners) corners.push_back(remap[c]);
        for (size_t i = 0; i < corners.size(); ++i)
            for (size_t j = i + 1; j < corners.size(); ++j)
                if (corners[i] == corners[j])
                    throw InputError(name + ": face " + std::to_string(f) +
                                     " collapses when seam vertices are welded (two corners at one point)");
        // Newell's vector area: zero when the corners are collinear (or the polygon folds flat).
        glm::dvec3 area(0.0);
        for (size_t i = 0; i < corners.size(); ++i)
            area += glm::cross(mesh.positions[corners[i]], mesh.positions[corners[(i + 1) % corners.size()]]);
        if (!(glm::length(area) > 1e-10 * diagonal * diagonal))
            throw InputError(name + ": face " + std::to_string(f) + " (vertices " + std::to_string(soup.faces[f].corners[0]) +
                             ", " + std::to_string(soup.faces[f].corners[1]) + ", " + std::to_string(soup.faces[f].corners[2]) +
                             (corners.size() > 3 ? ", ..." : "") + ") has no area: its corners are collinear");
        if (soup.faces[f].from_triangulation) {
            triangles.push_back(std::move(corners));
            triangle_film.push_back(filmOf(f));
        } else {
            kept.push_back(std::move(corners));
            kept_film.push_back(filmOf(f));
        }
    }

    // Candidate pairs: triangles sharing an edge, running opposite ways, making a good quad.
    std::unordered_map<uint64_t, std::vector<uint32_t>> edge_triangles;
    for (uint32_t t = 0; t < triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) edge_triangles[edgeKey(triangles[t][k], triangles[t][(k + 1) % 3])].push_back(t);
    std::vector<Candidate> candidates;
    std::vector<std::vector<uint32_t>> options_of(triangles.size()); // candidate indices per triangle
    for (const auto& [edge, tris] : edge_triangles) {
        if (tris.size() != 2 || triangle_film[tris[0]] != triangle_film[tris[1]]) continue;
        Candidate c;
        if (makeCandidate(mesh.positions, triangles[tris[0]], triangles[tris[1]], tris[0], tris[1], c)) {
            options_of[c.t1].push_back(uint32_t(candidates.size()));
            options_of[c.t2].push_back(uint32_t(candidates.size()));
            candidates.push_back(std::move(c));
        }
    }
    // Greedy by quality, best first, then augmenting paths (free - matched - matched - free)
    // that turn one pair into two: more triangles covered.
    std::vector<uint32_t> order(candidates.size());
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return candidates[a].score < candidates[b].score; });
    const int64_t kFree = -1;
    std::vector<int64_t> match(triangles.size(), kFree); // candidate index per triangle
    auto other = [&](uint32_t cand, uint32_t t) { return candidates[cand].t1 == t ? candidates[cand].t2 : candidates[cand].t1; };
    // Exporters (Blender's among them) write each quad as two consecutive triangles, with
    // either diagonal: take the most such consecutive pairs first (best quality among equals),
    // so a better-looking pair across two quads never splits both.
    {
        std::unordered_map<uint64_t, uint32_t> candidate_of; // (t, t + 1) -> candidate
        for (uint32_t c = 0; c < candidates.size(); ++c)
            if (candidates[c].t2 == candidates[c].t1 + 1 || candidates[c].t1 == candidates[c].t2 + 1)
                candidate_of[std::min(candidates[c].t1, candidates[c].t2)] = c;
        const size_t count = triangles.size();
        std::vector<int> pairs(count + 2, 0);
        std::vector<double> cost(count + 2, 0.0);
        std::vector<bool> take(count + 1, false);
        for (size_t i = count; i-- > 0;) {
            pairs[i] = pairs[i + 1], cost[i] = cost[i + 1];
            const auto it = candidate_of.find(uint32_t(i));
            if (it == candidate_of.end()) continue;
            const int with = 1 + pairs[i + 2];
            const double with_cost = candidates[it->second].score + cost[i + 2];
            if (with > pairs[i] || (with == pairs[i] && with_cost < cost[i])) {
                pairs[i] = with, cost[i] = with_cost;
                take[i] = true;
            }
        }
        for (size_t i = 0; i < count;) {
            if (take[i]) {
                const uint32_t c = candidate_of[uint32_t(i)];
                match[candidates[c].t1] = match[candidates[c].t2] = c;
                i += 2;
            } else {
                ++i;
            }
        }
    }
    for (uint32_t c : order)
        if (match[candidates[c].t1] == kFree && match[candidates[c].t2] == kFree)
            match[candidates[c].t1] = match[candidates[c].t2] = c;
    for (bool improved = true; improved;) {
        improved = false;
        for (uint32_t u = 0; u < triangles.size(); ++u) {
            if (match[u] != kFree) continue;
            for (uint32_t cu : options_of[u]) {
                const uint32_t v = other(cu, u);
                if (match[v] == kFree) { // a plain free pair the greedy pass could not take before
                    match[u] = match[v] = cu;
                    improved = true;
                    break;
                }
                const uint32_t w = other(uint32_t(match[v]), v);
                bool done = false;
                for (uint32_t cw : options_of[w]) {
                    const uint32_t x = other(cw, w);
                    if (x == v || x == u || match[x] != kFree) continue;
                    match[u] = match[v] = cu;
                    match[w] = match[x] = cw;
                    done = improved = true;
                    break;
                }
                if (done) break;
            }
        }
    }

    std::vector<bool> emitted(candidates.size(), false);
    for (uint32_t t = 0; t < triangles.size(); ++t) {
        if (match[t] == kFree) {
            mesh.faces.push_back(triangles[t]);
            mesh.face_film.push_back(triangle_film[t]);
            ++mesh.triangles;
        } else if (!emitted[size_t(match[t])]) {
            emitted[size_t(match[t])] = true;
            mesh.faces.push_back(candidates[size_t(match[t])].quad);
            mesh.face_film.push_back(triangle_film[t]);
            ++mesh.quads;
        }
    }
    for (size_t k = 0; k < kept.size(); ++k) {
        auto& f = kept[k];
        if (f.size() == 3) ++mesh.triangles;
        else if (f.size() == 4) ++mesh.quads;
        else ++mesh.ngons;
        mesh.faces.push_back(std::move(f));
        mesh.face_film.push_back(kept_film[k]);
    }
    // Film by film (a stable order: one film's faces stay as they were), so that each film's
    // patches are one range of the grid.
    std::vector<size_t> by_film(mesh.faces.size());
    std::iota(by_film.begin(), by_film.end(), size_t(0));
    std::stable_sort(by_film.begin(), by_film.end(), [&](size_t a, size_t b) { return mesh.face_film[a] < mesh.face_film[b]; });
    std::vector<std::vector<uint32_t>> faces;
    std::vector<uint32_t> face_film;
    for (size_t k : by_film) {
        faces.push_back(std::move(mesh.faces[k]));
        face_film.push_back(mesh.face_film[k]);
    }
    mesh.faces = std::move(faces);
    mesh.face_film = std::move(face_film);
    return mesh;
}

MeshTopology analyseTopology(size_t vertex_count, const std::vector<std::vector<uint32_t>>& faces) {
    MeshTopology t;
    t.faces = int(faces.size());
    struct EdgeUse { int forward = 0, backward = 0; };
    std::unordered_map<uint64_t, EdgeUse> edges;
    std::vector<int> valence(vertex_count, 0);
    std::vector<uint32_t> parent(vertex_count);
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    for (const auto& f : faces)
        for (size_t k = 0; k < f.size(); ++k) {
            const uint32_t a = f[k], b = f[(k + 1) % f.size()];
            auto& use = edges[edgeKey(a, b)];
            (a < b ? use.forward : use.backward)++;
            ++valence[a];
            parent[find(a)] = find(b);
        }
    std::vector<bool> on_boundary(vertex_count, false);
    for (const auto& [key, use] : edges) {
        const int n = use.forward + use.backward;
        if (n == 1) {
            ++t.boundary_edges;
            on_boundary[key >> 32] = on_boundary[key & 0xffffffffu] = true;
        } else if (n > 2 || use.forward != 1) {
            ++t.non_manifold_edges;
            if (t.first_non_manifold.empty())
                t.first_non_manifold = "edge between vertices " + std::to_string(key >> 32) + " and " +
                                       std::to_string(key & 0xffffffffu) + " (" + std::to_string(n) + " faces" +
                                       (n == 2 ? ", facing opposite ways" : "") + ")";
        }
    }
    t.edges = int(edges.size());
    std::vector<bool> root_seen(vertex_count, false);
    for (size_t v = 0; v < vertex_count; ++v) {
        if (valence[v] == 0) continue;
        ++t.vertices;
        const int regular = on_boundary[v] ? 2 : 4;
        if (valence[v] != regular) ++t.extraordinary_vertices;
        const uint32_t r = find(uint32_t(v));
        if (!root_seen[r]) root_seen[r] = true, ++t.components;
    }
    t.euler_characteristic = t.vertices - t.edges + t.faces;
    return t;
}

} // namespace bubble
