#pragma once
// Each closed film's shape with dynamics of its own (shape_dynamics.h), over the cage the scene's
// films share: its control points and the flow's cells as samples of its surface, the film's
// surface tension and mean thickness from the flow's state at every step.
#include "fluid/fluid_grid.h"
#include "fluid/fluid_params.h"
#include "fluid/fluid_state.h"
#include "simulation/shape_dynamics.h"
#include "subdiv/subdivision_surface.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace bubble {

// A soap film's surface tension where the model carries no surfactant (Stam's): film-physics.md
// section 6's 25-35 mN/m, the low end.
inline constexpr double kSoapFilmSurfaceTension = 0.025; // N/m

// The film's surface tension over patches [first, end): the area-weighted mean of
// sigma_a - RT G (one face, N/m), or kSoapFilmSurfaceTension for Stam's model.
double filmSurfaceTension(const FluidGrid& grid, const FluidParams& params, const FluidState& state, uint32_t first, uint32_t end);

// How messages name film `film` of `surface`: "film 'NAME'", or "the film" where it has no name.
std::string filmLabel(const SubdivisionSurface& surface, size_t film);

class FilmShapes {
public:
    // Every film of `surface` (filmPhysics's patch ranges); InputError naming the scene `name`
    // for a film with a boundary: an open film has no enclosed air to hold its shape.
    FilmShapes(const SubdivisionSurface& surface, const FluidGrid& grid, const FluidParams& params, const std::string& name);

    void squash(double factor);                          // every film, at equal volume
    void poke(glm::dvec3 point_scene, double speed);     // the film nearest the point
    // `dt` on, each film with its surface tension and mean thickness in `state`.
    void step(double dt, const FluidGrid& grid, const FluidParams& params, const FluidState& state);
    // `cage` (every film's, scene units) with each film's control points where its shape is now.
    std::vector<glm::dvec3> cage(std::vector<glm::dvec3> cage) const;

    // simulate's figures: the enclosed volumes at the start and now (m^3, all films), the first
    // film's radius (m), surface tension, n = 2 frequency by Lamb (Hz), and its height (extent
    // along y through its centre, m) now, its least and greatest since the start and when it
    // first peaked (s since the start; null: not yet, or a resumed run), half a period from a squash.
    // With the volume `grid`'s surface (the flow's cells) encloses, all films (m^3).
    nlohmann::json figures(const FluidGrid& grid) const;
    // The films (filmPhysics's order) and the highest degree each one's cage lets move (below 2:
    // no deformation at all, only a translation).
    size_t count() const { return films_.size(); }
    int degree(size_t film) const { return films_[film].dynamics.degree(); }
    // Every film's state, for checkpoints, and back (std::invalid_argument on a wrong size).
    std::vector<double> state() const;
    // `resumed`: a checkpoint's, whose release this run did not see (its first peak stays null).
    void setState(const std::vector<double>& state, bool resumed = true);

private:
    struct Film {
        ShapeDynamics dynamics;
        std::vector<uint32_t> vertices; // its control points in the cage
        FilmMaterial material;          // at the last step
    };
    double height() const; // the first film's
    std::vector<Film> films_;
    std::vector<FilmPhysics> ranges_;
    double metres_per_unit_ = 1;
    // The first film's height over the run.
    double time_ = 0, height_min_ = 0, height_max_ = 0, height_last_ = 0;
    bool rising_ = false;
    std::optional<double> first_peak_;
    bool peak_since_release_ = true;
};

} // namespace bubble
