#pragma once
// A closed bubble's shape with dynamics of its own (docs/physics.md, "A shape that moves"):
// the surface as a radial displacement about the enclosed volume's centroid, expanded in real
// spherical harmonics of degree 1 to kShapeDegree. Each mode has Lamb's mass (the air inside
// and outside, potential flow, and the film's rho_w h), the restoring force of twice sigma
// linearised about the round bubble, and a damping from the air's viscosity; degree 0 is held
// by the enclosed volume (the gas pressure), degree 1 is a free translation. Each mode is
// advanced by the exact propagator of its damped oscillator, so any time step is stable and
// needs no sub-steps. The cage follows: the Catmull-Clark limit point of each control point is
// moved radially by the ratio of the modal radius now to the radius the initial shape had along
// its direction (what the cage holds beyond kShapeDegree is kept), and the cage is solved for
// that has those limit points. A cage of P control points moves the degrees it can hold,
// (n + 1)^2 <= P (the cube's 8: degree 1 alone, a translation); finer ones keep the initial
// shape's amplitudes. CPU, deterministic.
#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace bubble {

inline constexpr int kShapeDegree = 8;
inline constexpr int kShapeModes = (kShapeDegree + 1) * (kShapeDegree + 1); // degree 0 included

// The real spherical harmonics of degree 0 to `degree` at unit direction `u`, orthonormal on the
// unit sphere, at index n^2 + n + m (m from -n to n: sin(|m| phi) for m < 0, cos(m phi) for
// m > 0, phi about +z from +x); degree 1 is sqrt(3 / 4 pi) (y, z, x).
std::vector<double> realSphericalHarmonics(int degree, glm::dvec3 u);

// A sample of the surface (a cell of the flow's grid): world position and outward unit normal
// (m), and the area it stands for (m^2).
struct ShapeSample {
    glm::dvec3 position, normal;
    double area = 0;
};

// What the film makes of a mode in a step: its surface tension (one face, N/m) and mean
// thickness (m).
struct FilmMaterial {
    double surface_tension = 0.025;
    double thickness_m = 1e-6;
};

// One mode's oscillator: M a'' + D a' + K a = 0.
struct ShapeMode {
    double mass = 0;      // kg (per unit amplitude squared: amplitudes in m, harmonics orthonormal)
    double damping = 0;   // kg/s
    double stiffness = 0; // N/m
};
// Degree `n`'s oscillator on a round bubble of radius `radius` (m): Lamb's mass
// R^2 [rho_air R (2n + 1) / (n (n + 1)) + rho_w h], stiffness 2 sigma (n - 1)(n + 2) and the air's
// damping (the irrotational flow's and the Stokes layers' on both faces, docs/physics.md).
ShapeMode shapeMode(int n, double radius, const FilmMaterial& film);

class ShapeDynamics {
public:
    // `cage`: the film's control points (m) at rest, `quads` its faces (a closed quad mesh, indices
    // into `cage`); `surface`: samples of its limit surface.
    ShapeDynamics(std::vector<glm::dvec3> cage, const std::vector<std::array<uint32_t, 4>>& quads, const std::vector<ShapeSample>& surface);

    // Starts from the shape squashed by `factor` along y (x and z by 1 / sqrt(factor): the same
    // volume), at rest.
    void squash(double factor);
    // A push along the normal where the surface is nearest `point` (m): the surface there moves
    // inwards at `speed` (m/s; negative: outwards), the impulse spread over a cap about 20
    // degrees across and over the modes by their masses.
    void poke(glm::dvec3 point, double speed);
    // `dt` seconds on, with the film as it is now.
    void step(double dt, const FilmMaterial& film);

    // The cage now (the constructor's order), and the limit point of each of its control points.
    const std::vector<glm::dvec3>& cage() const { return cage_now_; }
    std::vector<glm::dvec3> limitPoints() const { return limitOf(cage_now_); }
    // The radius along unit direction `u` now (about centre()), m.
    double radiusAlong(glm::dvec3 u) const;
    glm::dvec3 centre() const;      // the enclosed volume's centroid now
    double radius() const { return radius_; } // of the sphere of the same volume
    int degree() const { return degree_; }     // the highest that moves
    double volume() const;          // enclosed by the modal shape, m^3
    double restVolume() const { return volume_; }
    // Amplitude (m) and velocity (m/s) of mode n^2 + n + m; degree 0 follows from the volume.
    double amplitude(int index) const { return amplitude_[size_t(index)]; }
    double velocity(int index) const { return velocity_[size_t(index)]; }

    // The state (amplitudes, velocities, the volume-keeping degree 0) as numbers, for checkpoints.
    std::vector<double> state() const;
    void setState(const std::vector<double>& state); // std::invalid_argument on a wrong size

private:
    void keepVolume(); // degree 0's amplitude from the volume
    void moveCage();   // cage_now_ from the modes
    std::vector<glm::dvec3> limitOf(const std::vector<glm::dvec3>& cage) const;
    // The modal radius where the harmonics take the values `y`: degree 1 is the initial shape's
    // (its offset from the centroid, which no mode moves: degree 1's modes move the centre).
    double radiusFrom(const std::vector<double>& y) const;

    std::vector<glm::dvec3> cage_, cage_now_;
    // Each control point's limit point: sum of weights x control points (Catmull-Clark's mask).
    std::vector<std::vector<std::pair<uint32_t, double>>> limit_mask_;
    std::vector<glm::dvec3> limit_rest_;              // the limit points at rest
    std::vector<std::vector<double>> limit_harmonics_; // at each limit point's direction
    std::vector<double> limit_rest_radius_;            // the initial modal radius there

    glm::dvec3 centre_{0.0}, rest_degree_one_{0.0};
    double radius_ = 0, volume_ = 0;
    int degree_ = kShapeDegree;
    std::vector<double> amplitude_, velocity_; // kShapeModes each; index 0: degree 0
    std::vector<ShapeSample> surface_;         // kept for squash()
};

} // namespace bubble
