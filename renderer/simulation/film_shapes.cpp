#include "simulation/film_shapes.h"

#include "fluid/state_fields.h"
#include "scene/input_error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace bubble {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The film's cells as samples of its surface (world m), normals turned outwards.
std::vector<ShapeSample> surfaceSamples(const FluidGrid& grid, double m, uint32_t first, uint32_t end) {
    std::vector<ShapeSample> samples;
    const double cell_fraction = 1.0 / (double(grid.n) * grid.n);
    forEachInterior(grid, [&](int p, int, int, int index) {
        if (uint32_t(p) < first || uint32_t(p) >= end) return;
        const size_t i = size_t(index);
        const glm::dvec3 normal = glm::cross(glm::dvec3(glm::vec3(grid.cell_pu[i])), glm::dvec3(glm::vec3(grid.cell_pv[i])));
        samples.push_back({glm::dvec3(glm::vec3(grid.cell_pos[i])) * m, glm::normalize(normal), double(grid.cell_pos[i].w) * cell_fraction * m * m});
    });
    glm::dvec3 mean(0.0);
    for (const ShapeSample& s : samples) mean += s.position / double(samples.size());
    double outward = 0;
    for (const ShapeSample& s : samples) outward += glm::dot(s.position - mean, s.normal) * s.area;
    if (outward < 0)
        for (ShapeSample& s : samples) s.normal = -s.normal;
    return samples;
}

} // namespace

double filmSurfaceTension(const FluidGrid& grid, const FluidParams& params, const FluidState& state, uint32_t first, uint32_t end) {
    if (params.model == FilmModel::Stam) return kSoapFilmSurfaceTension;
    const StateSlot g = stateSlot(stateField("surfactant"));
    const double rt = kGasConstant * params.temperature;
    double tension = 0, area = 0;
    forEachInterior(grid, [&](int p, int, int, int index) {
        if (uint32_t(p) < first || uint32_t(p) >= end) return;
        const double a = grid.cell_pos[size_t(index)].w;
        tension += (kWaterSurfaceTension - rt * state.cells[g.plane * grid.cellCount() + size_t(index)][int(g.lane)]) * a;
        area += a;
    });
    return area > 0 ? tension / area : kWaterSurfaceTension;
}

std::string filmLabel(const SubdivisionSurface& surface, size_t film) {
    return film < surface.films.size() && !surface.films[film].name.empty() ? "film '" + surface.films[film].name + "'" : "the film";
}

FilmShapes::FilmShapes(const SubdivisionSurface& surface, const FluidGrid& grid, const FluidParams& params, const std::string& name)
    : metres_per_unit_(params.metres_per_unit) {
    ranges_ = filmPhysics(params, grid.patches);
    for (size_t f = 0; f < ranges_.size(); ++f) {
        const FilmPhysics& range = ranges_[f];
        std::vector<uint32_t> vertices;
        int boundary_edges = 0;
        for (uint32_t p = range.first_patch; p < range.patch_end; ++p) {
            for (uint32_t v : surface.limit.quads()[p]) vertices.push_back(v);
            for (const PatchEdge& e : surface.atlas.edges[p]) boundary_edges += e.boundary() ? 1 : 0;
        }
        const std::string film = filmLabel(surface, f);
        if (boundary_edges > 0)
            throw InputError(name + ": shape dynamics: " + film + " is open (" + std::to_string(boundary_edges) +
                             " boundary edges): only a closed bubble encloses the air that holds its shape; run it without shape dynamics");
        std::sort(vertices.begin(), vertices.end());
        vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
        // A radius about a centre describes a sphere's topology alone: V - E + F = 2.
        std::set<std::pair<uint32_t, uint32_t>> edges;
        for (uint32_t p = range.first_patch; p < range.patch_end; ++p) {
            const std::array<uint32_t, 4>& q = surface.limit.quads()[p];
            for (int k = 0; k < 4; ++k) edges.insert(std::minmax(q[size_t(k)], q[size_t((k + 1) % 4)]));
        }
        const long euler = long(vertices.size()) - long(edges.size()) + long(range.patch_end - range.first_patch);
        if (euler != 2)
            throw InputError(name + ": shape dynamics: " + film + " is closed but not a sphere's topology (Euler characteristic " +
                             std::to_string(euler) + ": a torus or a handle): a bubble's shape is a radius about its centre; run it without shape dynamics");
        std::vector<glm::dvec3> cage;
        for (uint32_t v : vertices) cage.push_back(surface.limit.cagePositions()[v] * params.metres_per_unit);
        std::vector<std::array<uint32_t, 4>> quads; // in the film's own numbering
        for (uint32_t p = range.first_patch; p < range.patch_end; ++p) {
            std::array<uint32_t, 4> q = surface.limit.quads()[p];
            for (uint32_t& v : q) v = uint32_t(std::lower_bound(vertices.begin(), vertices.end(), v) - vertices.begin());
            quads.push_back(q);
        }
        films_.push_back({ShapeDynamics(cage, quads, surfaceSamples(grid, params.metres_per_unit, range.first_patch, range.patch_end)),
                          vertices, {}});
    }
    height_min_ = height_max_ = height_last_ = height();
}

double FilmShapes::height() const {
    const ShapeDynamics& d = films_.front().dynamics;
    return d.radiusAlong({0, 1, 0}) + d.radiusAlong({0, -1, 0});
}

void FilmShapes::squash(double factor) {
    for (Film& f : films_) f.dynamics.squash(factor);
    height_min_ = height_max_ = height_last_ = height();
}

void FilmShapes::poke(glm::dvec3 point_scene, double speed) {
    const glm::dvec3 point = point_scene * metres_per_unit_;
    Film* nearest = nullptr;
    double best = std::numeric_limits<double>::infinity();
    for (Film& f : films_) {
        const glm::dvec3 d = point - f.dynamics.centre();
        const double gap = std::abs(glm::length(d) - f.dynamics.radiusAlong(d));
        if (gap < best) {
            best = gap;
            nearest = &f;
        }
    }
    if (nearest) nearest->dynamics.poke(point, speed);
}

void FilmShapes::step(double dt, const FluidGrid& grid, const FluidParams& params, const FluidState& state) {
    const std::vector<FilmPhysics> ranges = filmPhysics(params, grid.patches);
    for (size_t f = 0; f < films_.size(); ++f) {
        Film& film = films_[f];
        const FilmPhysics& range = ranges[f];
        double volume_nm = 0, area = 0; // the film's mean thickness
        forEachInterior(grid, [&](int p, int, int, int index) {
            if (uint32_t(p) < range.first_patch || uint32_t(p) >= range.patch_end) return;
            volume_nm += double(state.cells[size_t(index)].z) * grid.cell_pos[size_t(index)].w;
            area += grid.cell_pos[size_t(index)].w;
        });
        film.material.thickness_m = area > 0 ? std::max(volume_nm / area, 0.0) * 1e-9 : 0.0;
        film.material.surface_tension = filmSurfaceTension(grid, params, state, range.first_patch, range.patch_end);
        film.dynamics.step(dt, film.material);
    }
    time_ += dt;
    const double now = height();
    if (rising_ && now < height_last_ && !first_peak_ && peak_since_release_) first_peak_ = time_ - dt;
    rising_ = now > height_last_;
    height_last_ = now;
    height_min_ = std::min(height_min_, now);
    height_max_ = std::max(height_max_, now);
}

std::vector<glm::dvec3> FilmShapes::cage(std::vector<glm::dvec3> cage) const {
    for (const Film& f : films_) {
        const std::vector<glm::dvec3> moved = f.dynamics.cage();
        for (size_t k = 0; k < f.vertices.size(); ++k) cage[f.vertices[k]] = moved[k] / metres_per_unit_;
    }
    return cage;
}

nlohmann::json FilmShapes::figures(const FluidGrid& grid) const {
    double start = 0, now = 0, surface = 0;
    for (size_t f = 0; f < films_.size(); ++f) {
        start += films_[f].dynamics.restVolume();
        now += films_[f].dynamics.volume();
        // The divergence theorem over the cells, about the film's centre.
        const glm::dvec3 centre = films_[f].dynamics.centre();
        for (const ShapeSample& s : surfaceSamples(grid, metres_per_unit_, ranges_[f].first_patch, ranges_[f].patch_end))
            surface += glm::dot(s.position - centre, s.normal) * s.area / 3;
    }
    const Film& first = films_.front();
    const ShapeMode n2 = shapeMode(2, first.dynamics.radius(), first.material);
    return {
        {"shape_volume_start_m3", start},
        {"shape_volume_end_m3", now},
        {"shape_surface_volume_m3", surface},
        {"shape_radius_m", first.dynamics.radius()},
        {"shape_surface_tension_n_per_m", first.material.surface_tension},
        {"shape_n2_lamb_hz", std::sqrt(n2.stiffness / n2.mass) / (2 * kPi)},
        {"shape_height_m", height_last_},
        {"shape_height_min_m", height_min_},
        {"shape_height_max_m", height_max_},
        {"shape_first_peak_s", first_peak_ ? nlohmann::json(*first_peak_) : nlohmann::json()},
    };
}

std::vector<double> FilmShapes::state() const {
    std::vector<double> out;
    for (const Film& f : films_) {
        const std::vector<double> s = f.dynamics.state();
        out.insert(out.end(), s.begin(), s.end());
    }
    return out;
}

void FilmShapes::setState(const std::vector<double>& state, bool resumed) {
    const size_t each = 2 * size_t(kShapeModes);
    if (state.size() != each * films_.size())
        throw std::invalid_argument("shape dynamics: a state of " + std::to_string(state.size()) + " numbers for " +
                                    std::to_string(films_.size()) + " films");
    for (size_t f = 0; f < films_.size(); ++f)
        films_[f].dynamics.setState(std::vector<double>(state.begin() + long(f * each), state.begin() + long((f + 1) * each)));
    time_ = 0; // the height's record starts again from the resumed shape
    height_min_ = height_max_ = height_last_ = height();
    rising_ = false;
    first_peak_.reset();
    peak_since_release_ = !resumed; // a resumed run did not see the release
}

} // namespace bubble
