#include "export/film_mesh.h"

#include "subdiv/limit_surface_gpu.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace bubble {

std::vector<LimitPoint> tessellatedLimitPoints(vk::Context& context, const LimitSurface& surface, int tessellation) {
    requireTessellationLimits(context, uint64_t(surface.patchCount()), uint32_t(tessellation));
    GpuLimitEvaluator evaluator(context, surface);
    std::vector<SurfaceSample> samples;
    for (int p = 0; p < surface.patchCount(); ++p)
        for (int j = 0; j <= tessellation; ++j)
            for (int i = 0; i <= tessellation; ++i) samples.push_back({p, float(i) / tessellation, float(j) / tessellation});
    const LimitSampleSet set(context, surface, samples);
    return evaluator.evaluate(set);
}

std::vector<glm::dvec3> limitNormals(const std::vector<LimitPoint>& points, int n) {
    const int side = n + 1;
    std::vector<glm::dvec3> normals(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
        if (points[k].tryNormal(normals[k])) continue;
        const int patch_start = int(k) / (side * side) * side * side, i = int(k) % side, j = int(k) / side % side;
        auto at = [&](int x, int y) { return points[size_t(patch_start + std::clamp(y, 0, n) * side + std::clamp(x, 0, n))].position; };
        const LimitPoint around{points[k].position, at(i + 1, j) - at(i - 1, j), at(i, j + 1) - at(i, j - 1)};
        if (!around.tryNormal(normals[k])) normals[k] = glm::dvec3(0, 0, 1);
    }
    return normals;
}

FilmMesh tessellateFilm(vk::Context& context, const LimitSurface& surface, uint32_t tessellation, const AtlasLayout& atlas) {
    const int t = int(tessellation), side = t + 1;
    const std::vector<LimitPoint> points = tessellatedLimitPoints(context, surface, t);
    const std::vector<glm::dvec3> normals = limitNormals(points, t);
    FilmMesh mesh;
    mesh.positions.resize(points.size());
    mesh.normals.resize(points.size());
    mesh.uvs.resize(points.size());

    // Welding: border vertices that coincide (to a millionth of the surface's size) take the
    // first one's position and the mean of their normals. Keys are rounded positions; a pair
    // straddling a rounding boundary is found by looking at the neighbouring keys too.
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& p : points) lo = glm::min(lo, p.position), hi = glm::max(hi, p.position);
    const double cell = std::max(glm::length(hi - lo), 1e-30) * 1e-6;
    using Key = std::tuple<long long, long long, long long>;
    std::map<Key, std::vector<size_t>> groups;
    auto keyOf = [&](const glm::dvec3& p, glm::ivec3 offset) {
        return Key{std::llround(p.x / cell) + offset.x, std::llround(p.y / cell) + offset.y, std::llround(p.z / cell) + offset.z};
    };
    std::vector<size_t> representative(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
        representative[k] = k;
        const int i = int(k) % side, j = int(k) / side % side;
        if (i != 0 && j != 0 && i != t && j != t) continue; // interior: never shared
        bool found = false;
        for (int dz = -1; dz <= 1 && !found; ++dz)
            for (int dy = -1; dy <= 1 && !found; ++dy)
                for (int dx = -1; dx <= 1 && !found; ++dx) {
                    auto it = groups.find(keyOf(points[k].position, {dx, dy, dz}));
                    if (it == groups.end()) continue;
                    for (size_t other : it->second)
                        if (glm::length(points[other].position - points[k].position) <= cell) {
                            representative[k] = representative[other];
                            found = true;
                            break;
                        }
                }
        groups[keyOf(points[k].position, {0, 0, 0})].push_back(k);
    }
    std::vector<glm::dvec3> normal_sum(points.size(), glm::dvec3(0));
    for (size_t k = 0; k < points.size(); ++k) normal_sum[representative[k]] += normals[k];
    for (size_t k = 0; k < points.size(); ++k) {
        const size_t r = representative[k];
        if (r == k) ++mesh.distinct_positions;
        mesh.positions[k] = glm::vec3(points[r].position);
        const glm::dvec3 n = normal_sum[r];
        mesh.normals[k] = glm::vec3(glm::length(n) > 0 ? glm::normalize(n) : normals[k]);
        const int patch = int(k) / (side * side), i = int(k) % side, j = int(k) / side % side;
        mesh.uvs[k] = glm::vec2(atlas.uv(patch, double(i) / t, double(j) / t));
    }
    for (int p = 0; p < surface.patchCount(); ++p)
        for (int j = 0; j < t; ++j)
            for (int i = 0; i < t; ++i) {
                const uint32_t a = uint32_t(p * side * side + j * side + i), b = a + 1, c = a + uint32_t(side) + 1, d = a + uint32_t(side);
                mesh.indices.insert(mesh.indices.end(), {a, b, c, a, c, d});
            }
    return mesh;
}

} // namespace bubble
