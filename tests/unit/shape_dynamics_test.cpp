// The bubble's own shape (simulation/shape_dynamics.h) against Lamb's and Rayleigh's result for
// a round bubble: its n = 2 frequency at two sizes, the volume it keeps and the decay it derives.
#include "simulation/shape_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace bubble {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A round bubble of `radius` about `centre`: samples on a latitude-longitude grid (cell
// centres, their areas), and a cage: a cube's faces cut into 6 x 6 quads, on a larger sphere.
struct RoundBubble {
    std::vector<ShapeSample> surface;
    std::vector<glm::dvec3> cage;
    std::vector<std::array<uint32_t, 4>> quads;
};
void cubeSphere(RoundBubble& b, double radius, glm::dvec3 centre) {
    constexpr int k = 6;
    std::map<std::array<int, 3>, uint32_t> index; // welded by the cube's lattice point
    auto vertex = [&](std::array<int, 3> at) {
        auto [it, added] = index.insert({at, uint32_t(b.cage.size())});
        if (added) b.cage.push_back(centre + radius * glm::normalize(glm::dvec3(at[0], at[1], at[2])));
        return it->second;
    };
    for (int axis = 0; axis < 3; ++axis)
        for (int side : {-k, k})
            for (int i = -k; i < k; i += 2)
                for (int j = -k; j < k; j += 2) {
                    std::array<uint32_t, 4> q;
                    const int corner[4][2] = {{i, j}, {i + 2, j}, {i + 2, j + 2}, {i, j + 2}};
                    for (int c = 0; c < 4; ++c) {
                        std::array<int, 3> at;
                        at[size_t(axis)] = side;
                        at[size_t((axis + 1) % 3)] = corner[c][0];
                        at[size_t((axis + 2) % 3)] = corner[c][1];
                        q[size_t(c)] = vertex(at);
                    }
                    b.quads.push_back(q);
                }
}
RoundBubble roundBubble(double radius, glm::dvec3 centre = glm::dvec3(0.0)) {
    RoundBubble b;
    constexpr int rings = 48, around = 96;
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < around; ++j) {
            const double t0 = kPi * i / rings, t1 = kPi * (i + 1) / rings, theta = 0.5 * (t0 + t1), phi = 2 * kPi * (j + 0.5) / around;
            const glm::dvec3 u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            b.surface.push_back({centre + radius * u, u, radius * radius * (std::cos(t0) - std::cos(t1)) * 2 * kPi / around});
        }
    cubeSphere(b, 1.05 * radius, centre);
    return b;
}

// Lamb's frequency, written out here on its own: omega^2 = 2 sigma (n - 1)(n + 2) /
// (R^2 [rho_air R (2n + 1) / (n (n + 1)) + rho_w h]).
double lambHz(int n, double radius, double sigma, double h) {
    const double rho_air = 1.184, rho_w = 1000;
    const double omega2 = 2 * sigma * (n - 1) * (n + 2) / (radius * radius * (rho_air * radius * (2 * n + 1) / (n * (n + 1.0)) + rho_w * h));
    return std::sqrt(omega2) / (2 * kPi);
}

// The radius along y over `seconds` in steps of `dt`, after a squash by `factor`.
std::vector<double> ringDown(double radius, double factor, double seconds, double dt, const FilmMaterial& film) {
    const RoundBubble b = roundBubble(radius, {0.3, -0.1, 0.2});
    ShapeDynamics shape(b.cage, b.quads, b.surface);
    shape.squash(factor);
    std::vector<double> ry{shape.radiusAlong({0, 1, 0})};
    for (double t = 0; t < seconds - 0.5 * dt; t += dt) {
        shape.step(dt, film);
        ry.push_back(shape.radiusAlong({0, 1, 0}));
        EXPECT_NEAR(shape.volume() / shape.restVolume(), 1.0, 1e-12);
    }
    return ry;
}

// The mean period of a signal (upward crossings of its mean, interpolated).
double periodOf(const std::vector<double>& v, double dt) {
    double mean = 0;
    for (double x : v) mean += x / double(v.size());
    std::vector<double> up;
    for (size_t i = 1; i < v.size(); ++i)
        if (v[i - 1] < mean && v[i] >= mean) up.push_back(dt * (double(i - 1) + (mean - v[i - 1]) / (v[i] - v[i - 1])));
    return up.size() > 1 ? (up.back() - up.front()) / double(up.size() - 1) : 0.0;
}

TEST(ShapeDynamics, HarmonicsAreOrthonormal) {
    // A fine latitude-longitude sum of Y_j Y_k: 1 on the diagonal, 0 off it.
    constexpr int rings = 64, around = 128;
    std::vector<double> gram(size_t(kShapeModes * kShapeModes), 0.0);
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < around; ++j) {
            const double t0 = kPi * i / rings, t1 = kPi * (i + 1) / rings, theta = 0.5 * (t0 + t1), phi = 2 * kPi * (j + 0.5) / around;
            const std::vector<double> y = realSphericalHarmonics(kShapeDegree, {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
            const double w = (std::cos(t0) - std::cos(t1)) * 2 * kPi / around;
            for (int a = 0; a < kShapeModes; ++a)
                for (int c = 0; c < kShapeModes; ++c) gram[size_t(a * kShapeModes + c)] += y[size_t(a)] * y[size_t(c)] * w;
        }
    for (int a = 0; a < kShapeModes; ++a)
        for (int c = 0; c < kShapeModes; ++c) EXPECT_NEAR(gram[size_t(a * kShapeModes + c)], a == c ? 1.0 : 0.0, 2e-3) << a << " " << c;
    const std::vector<double> y = realSphericalHarmonics(1, {0.6, 0.0, 0.8});
    EXPECT_NEAR(y[3], std::sqrt(3 / (4 * kPi)) * 0.6, 1e-12); // degree 1: (y, z, x)
    EXPECT_NEAR(y[2], std::sqrt(3 / (4 * kPi)) * 0.8, 1e-12);
}

TEST(ShapeDynamics, RoundBubbleStaysRound) {
    const RoundBubble b = roundBubble(0.04, {1, 2, 3});
    ShapeDynamics shape(b.cage, b.quads, b.surface);
    EXPECT_NEAR(shape.radius(), 0.04, 1e-4);
    EXPECT_NEAR(glm::length(shape.centre() - glm::dvec3(1, 2, 3)), 0.0, 1e-6);
    for (int s = 0; s < 100; ++s) shape.step(0.01, {});
    const std::vector<glm::dvec3> cage = shape.cage();
    for (size_t i = 0; i < cage.size(); ++i) EXPECT_NEAR(glm::length(cage[i] - b.cage[i]), 0.0, 1e-6);
}

TEST(ShapeDynamics, SquashedBubbleRingsAtLambsFrequency) {
    const FilmMaterial film{0.025, 1e-6};
    double frequency[2];
    for (int k = 0; k < 2; ++k) {
        const double radius = k ? 0.04 : 0.02, dt = 1e-3;
        const std::vector<double> ry = ringDown(radius, 0.9, 1.0, dt, film);
        frequency[k] = 1 / periodOf(ry, dt);
        const double lamb = lambHz(2, radius, film.surface_tension, film.thickness_m);
        EXPECT_NEAR(frequency[k] / lamb, 1.0, 0.05) << "R " << radius << " m: " << frequency[k] << " Hz, Lamb " << lamb << " Hz";
        // Squashed along y: shorter there, and overshooting past round half a period later.
        EXPECT_LT(ry.front(), 0.97 * radius);
        double longest = 0;
        for (size_t i = 0; i < size_t(0.6 / (lamb * dt)); ++i) longest = std::max(longest, ry[i]);
        EXPECT_GT(longest, 1.02 * radius);
    }
    EXPECT_NEAR(lambHz(2, 0.04, 0.025, 1e-6), 8.8, 0.1); // the figure
    // Frequency ~ R^-1.5 (the film's mass apart): 2^1.5 between 2 and 4 cm.
    EXPECT_NEAR(frequency[0] / frequency[1], std::pow(2.0, 1.5), 0.1);
}

TEST(ShapeDynamics, CageLimitPointsLieOnTheShape) {
    // Squashed, then rung a while: each control point's limit point sits where the modal shape
    // moved the rest one, radially (the cage solved for those limit points).
    const RoundBubble b = roundBubble(0.03, {0.1, 0.2, 0.3});
    const ShapeDynamics rest(b.cage, b.quads, b.surface);
    ShapeDynamics shape(b.cage, b.quads, b.surface);
    shape.squash(0.85);
    shape.poke({0.1, 0.3, 0.3}, 0.1);
    shape.step(0.01, {});
    const std::vector<glm::dvec3> before = rest.limitPoints(), after = shape.limitPoints();
    double worst = 0;
    for (size_t v = 0; v < before.size(); ++v) {
        const glm::dvec3 u = before[v] - rest.centre();
        const glm::dvec3 want = shape.centre() + u * (shape.radiusAlong(u) / rest.radiusAlong(u));
        worst = std::max(worst, glm::length(after[v] - want));
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_GT(glm::length(shape.cage()[0] - b.cage[0]), 1e-4); // it moved
}

TEST(ShapeDynamics, AnyTimeStepIsStableAndExact) {
    // Each mode's propagator is exact: a step of most of a period lands where small steps do.
    const FilmMaterial film{0.025, 1e-6};
    const std::vector<double> fine = ringDown(0.04, 0.9, 0.6, 1e-3, film), coarse = ringDown(0.04, 0.9, 0.6, 0.1, film);
    EXPECT_NEAR(coarse.back(), fine.back(), 1e-9);
}

TEST(ShapeDynamics, OscillationDecaysByTheAirsDamping) {
    // Mode (2, 0)'s amplitude ring-down against the decay rate derived in docs/physics.md: the
    // potential flow's dissipation on both sides and the Stokes layers on the film's faces.
    const FilmMaterial film{0.025, 1e-6};
    const double radius = 0.04, mu = 1.184 * 1.562e-5, nu = 1.562e-5;
    const int n = 2;
    const double mass = radius * radius * (1.184 * radius * 5 / 6 + 1000 * film.thickness_m);
    const double omega = 2 * kPi * lambHz(n, radius, film.surface_tension, film.thickness_m);
    const double potential = 2 * mu * radius * 5 * (1.0 / 2 + 4.0 / 3);
    const double layers = mu / std::sqrt(2 * nu / omega) * radius * radius * 25 / 12;
    const double gamma = (potential + layers) / (2 * mass);
    EXPECT_GT(gamma, 0.3); // a few seconds' ring-down at 4 cm: the Stokes layers dominate
    EXPECT_LT(gamma, 2.0);

    const RoundBubble b = roundBubble(radius);
    ShapeDynamics shape(b.cage, b.quads, b.surface);
    shape.squash(0.95);
    const int index = n * n + n; // m = 0: the squash's mode
    const double start = shape.amplitude(index);
    // Peaks of |a| a period apart, over 2 s.
    const double period = 2 * kPi / omega, dt = period / 200;
    double t = 0, peak = 0;
    std::vector<std::pair<double, double>> peaks;
    for (int s = 1; t < 2.0; ++s) {
        shape.step(dt, film);
        t = s * dt;
        peak = std::max(peak, std::abs(shape.amplitude(index)));
        if (s % 200 == 100) { // half a period in: the far side's peak
            peaks.push_back({t, peak});
            peak = 0;
        }
    }
    ASSERT_GT(peaks.size(), 4u);
    const double measured = std::log(peaks.front().second / peaks.back().second) / (peaks.back().first - peaks.front().first);
    EXPECT_NEAR(measured / gamma, 1.0, 0.03) << "decay " << measured << " /s, derived " << gamma << " /s";
    EXPECT_LT(std::abs(shape.amplitude(index)), std::abs(start));
}

TEST(ShapeDynamics, PokePushesTheSurfaceInAtItsSpeed) {
    const RoundBubble b = roundBubble(0.03);
    ShapeDynamics shape(b.cage, b.quads, b.surface);
    shape.poke({1, 0, 0}, 0.2);
    // The surface at +x moves inwards at 0.2 m/s; the bubble as a whole drifts away from the push.
    const std::vector<double> y = realSphericalHarmonics(kShapeDegree, {1, 0, 0});
    double radial = 0;
    for (int k = 1; k < kShapeModes; ++k) radial += shape.velocity(k) * y[size_t(k)];
    EXPECT_NEAR(radial, -0.2, 1e-12);
    EXPECT_LT(shape.velocity(3), 0.0); // degree 1's x
    const double before = shape.radiusAlong({1, 0, 0});
    shape.step(0.002, {});
    EXPECT_LT(shape.radiusAlong({1, 0, 0}), before);
    EXPECT_LT(shape.centre().x, 0.0);
    EXPECT_NEAR(shape.volume() / shape.restVolume(), 1.0, 1e-12);
}

TEST(ShapeDynamics, StateRoundTrips) {
    const RoundBubble b = roundBubble(0.03);
    ShapeDynamics one(b.cage, b.quads, b.surface), two(b.cage, b.quads, b.surface);
    one.squash(0.8);
    one.step(0.013, {});
    two.setState(one.state());
    one.step(0.02, {});
    two.step(0.02, {});
    EXPECT_EQ(one.state(), two.state());
    EXPECT_THROW(two.setState({1.0, 2.0}), std::invalid_argument);
}

} // namespace
} // namespace bubble
