#include "simulation/shape_dynamics.h"

#include "fluid/fluid_params.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace bubble {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kDegreeOneBegin = 1, kDegreeTwoBegin = 4; // indices n^2 of degrees 1 and 2
// Y_1,m = kDegreeOne (y, z, x)
const double kDegreeOne = std::sqrt(3.0 / (4.0 * kPi));

constexpr double kPokeWidth = 0.35; // radians: a push about 20 degrees across

int degreeOf(int index) { return int(std::sqrt(double(index))); }

// Gauss-Legendre in cos(theta) times a uniform ring in phi: exact for r^3 of the modal radius
// (degree 3 kShapeDegree) and so for the volume.
struct SphereQuadrature {
    std::vector<glm::dvec3> direction;
    std::vector<double> weight; // solid angle
    std::vector<std::vector<double>> harmonics;
    SphereQuadrature() {
        constexpr int rings = 3 * kShapeDegree / 2 + 2, around = 2 * rings;
        for (int i = 0; i < rings; ++i) {
            double x = std::cos(kPi * (i + 0.75) / (rings + 0.5)), w = 0; // Newton from the usual guess
            for (int it = 0; it < 100; ++it) {
                double p0 = 1, p1 = x;
                for (int k = 2; k <= rings; ++k) {
                    const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                    p0 = p1;
                    p1 = p2;
                }
                const double dp = rings * (x * p1 - p0) / (x * x - 1);
                const double dx = p1 / dp;
                x -= dx;
                w = 2.0 / ((1 - x * x) * dp * dp);
                if (std::abs(dx) < 1e-15) break;
            }
            const double s = std::sqrt(std::max(1 - x * x, 0.0));
            for (int j = 0; j < around; ++j) {
                const double phi = 2 * kPi * j / around;
                direction.push_back({s * std::cos(phi), s * std::sin(phi), x});
                weight.push_back(w * 2 * kPi / around);
                harmonics.push_back(realSphericalHarmonics(kShapeDegree, direction.back()));
            }
        }
    }
};

const SphereQuadrature& sphereQuadrature() {
    static const SphereQuadrature q;
    return q;
}

// The radial function's expansion about `centre` of a surface given by samples, against a
// sphere of `radius`: a_k = integral of (r - radius) Y_k over solid angle.
std::vector<double> project(const std::vector<ShapeSample>& samples, glm::dvec3 centre, double radius) {
    std::vector<double> solid(samples.size());
    double total = 0;
    for (size_t j = 0; j < samples.size(); ++j) {
        const glm::dvec3 d = samples[j].position - centre;
        const double r = glm::length(d);
        solid[j] = samples[j].area * std::max(glm::dot(samples[j].normal, d / r), 0.0) / (r * r);
        total += solid[j];
    }
    std::vector<double> a(kShapeModes, 0.0);
    for (size_t j = 0; j < samples.size(); ++j) {
        const glm::dvec3 d = samples[j].position - centre;
        const double r = glm::length(d), w = solid[j] * 4 * kPi / total; // the sphere's whole solid angle
        const std::vector<double> y = realSphericalHarmonics(kShapeDegree, d / r);
        for (int k = 0; k < kShapeModes; ++k) a[size_t(k)] += (r - radius) * y[size_t(k)] * w;
    }
    return a;
}

// The exact propagator of M a'' + D a' + K a = 0 over `t`.
void propagate(const ShapeMode& mode, double t, double& a, double& v) {
    const double gamma = 0.5 * mode.damping / mode.mass, w0_squared = mode.stiffness / mode.mass;
    const double q = w0_squared - gamma * gamma;
    double ec, es; // e^(-gamma t) times c(t) and s(t): cos and sin / w, cosh and sinh / w, or 1 and t
    if (q > 0) {
        const double w = std::sqrt(q), e = std::exp(-gamma * t);
        ec = e * std::cos(w * t);
        es = e * std::sin(w * t) / w;
    } else {
        const double w = std::sqrt(-q);
        const double grow = std::exp((w - gamma) * t), shrink = std::exp(-(w + gamma) * t);
        ec = 0.5 * (grow + shrink);
        es = w * t > 1e-6 ? (grow - shrink) / (2 * w) : std::exp(-gamma * t) * t;
    }
    const double a0 = a, v0 = v;
    a = a0 * ec + (v0 + gamma * a0) * es;
    v = v0 * ec - (w0_squared * a0 + gamma * v0) * es;
}

} // namespace

std::vector<double> realSphericalHarmonics(int degree, glm::dvec3 u) {
    std::vector<double> y(size_t((degree + 1) * (degree + 1)), 0.0);
    const double x = std::clamp(u.z, -1.0, 1.0), s = std::sqrt(std::max(1 - x * x, 0.0));
    const double phi = std::atan2(u.y, u.x);
    // Associated Legendre functions (no Condon-Shortley phase) by the usual recurrences.
    std::vector<double> p(size_t((degree + 1) * (degree + 1)), 0.0);
    auto at = [&](int n, int m) -> double& { return p[size_t(n * (degree + 1) + m)]; };
    at(0, 0) = 1;
    for (int m = 1; m <= degree; ++m) at(m, m) = at(m - 1, m - 1) * (2 * m - 1) * s;
    for (int m = 0; m < degree; ++m) at(m + 1, m) = x * (2 * m + 1) * at(m, m);
    for (int m = 0; m <= degree; ++m)
        for (int n = m + 2; n <= degree; ++n) at(n, m) = ((2 * n - 1) * x * at(n - 1, m) - (n + m - 1) * at(n - 2, m)) / (n - m);
    for (int n = 0; n <= degree; ++n) {
        for (int m = 0; m <= n; ++m) {
            double ratio = 1; // (n - m)! / (n + m)!
            for (int k = n - m + 1; k <= n + m; ++k) ratio /= k;
            const double norm = std::sqrt((2 * n + 1) / (4 * kPi) * ratio) * at(n, m);
            if (m == 0) {
                y[size_t(n * n + n)] = norm;
            } else {
                y[size_t(n * n + n + m)] = std::sqrt(2.0) * norm * std::cos(m * phi);
                y[size_t(n * n + n - m)] = std::sqrt(2.0) * norm * std::sin(m * phi);
            }
        }
    }
    return y;
}

ShapeMode shapeMode(int n, double radius, const FilmMaterial& film) {
    const double r = radius, nn = n * (n + 1.0), mu = kAirDensity * kAirViscosity;
    ShapeMode mode;
    mode.mass = r * r * (kAirDensity * r * (2 * n + 1) / nn + kLiquidDensity * film.thickness_m);
    mode.stiffness = 2 * film.surface_tension * (n - 1) * (n + 2);
    // The potential flow's own dissipation, inside ((n - 1) / n) and outside ((n + 2) / (n + 1)):
    // Lamb's decay rates for a drop and a bubble, with each side's mass (for n = 1 Levich's drag).
    mode.damping = 2 * mu * r * (2 * n + 1) * ((n - 1.0) / n + (n + 2.0) / (n + 1.0));
    if (mode.stiffness > 0) {
        // The two sides' potential flows slip past the film at (1/n + 1/(n+1)) / 2 of the radial
        // speed each way; a Stokes layer of thickness sqrt(2 nu / omega) on each face takes it up.
        const double omega = std::sqrt(mode.stiffness / mode.mass), layer = std::sqrt(2 * kAirViscosity / omega);
        mode.damping += mu / layer * r * r * (2 * n + 1) * (2 * n + 1) / (2 * nn);
    }
    return mode;
}

ShapeDynamics::ShapeDynamics(std::vector<glm::dvec3> cage, const std::vector<std::array<uint32_t, 4>>& quads,
                             const std::vector<ShapeSample>& surface)
    : cage_(std::move(cage)), amplitude_(kShapeModes, 0.0), velocity_(kShapeModes, 0.0), surface_(surface) {
    // The enclosed volume and its centroid by the divergence theorem over the samples, about
    // their mean position (about a far origin the samples' quadrature error would be multiplied).
    glm::dvec3 origin(0.0);
    double area = 0;
    for (const ShapeSample& s : surface) {
        origin += s.position * s.area;
        area += s.area;
    }
    origin /= area;
    double enclosed = 0;
    glm::dvec3 moment(0.0);
    for (const ShapeSample& s : surface) {
        const glm::dvec3 x = s.position - origin;
        enclosed += glm::dot(x, s.normal) * s.area / 3;
        moment += 0.5 * x * x * s.normal * s.area;
    }
    if (!(enclosed > 0)) throw std::invalid_argument("shape dynamics: the surface encloses no volume (is it closed and outward-facing?)");
    centre_ = origin + moment / enclosed;
    radius_ = std::cbrt(3 * enclosed / (4 * kPi));
    const std::vector<double> rest = project(surface, centre_, radius_);
    for (int k = 0; k < kShapeModes; ++k)
        if (k < kDegreeOneBegin || k >= kDegreeTwoBegin) amplitude_[size_t(k)] = rest[size_t(k)];
    amplitude_[1] = amplitude_[2] = amplitude_[3] = 0; // degree 1: the translation from the start
    rest_degree_one_ = {rest[1], rest[2], rest[3]};
    volume_ = 0;
    volume_ = volume();
    // A closed quad mesh's limit point of control point v of valence n: (n^2 v + 4 sum of its
    // edge neighbours + sum of its faces' opposite corners) / (n (n + 5)).
    std::vector<std::vector<std::pair<uint32_t, double>>> mask(cage_.size());
    std::vector<int> valence(cage_.size(), 0);
    for (const auto& q : quads)
        for (int k = 0; k < 4; ++k) {
            const uint32_t v = q[size_t(k)];
            ++valence[v];
            mask[v].push_back({q[size_t((k + 1) % 4)], 2.0});
            mask[v].push_back({q[size_t((k + 3) % 4)], 2.0});
            mask[v].push_back({q[size_t((k + 2) % 4)], 1.0});
        }
    limit_mask_.resize(cage_.size());
    for (size_t v = 0; v < cage_.size(); ++v) {
        const double n = valence[v];
        if (n < 3) throw std::invalid_argument("shape dynamics: a control point of valence " + std::to_string(valence[v]) + " (the cage is not a closed quad mesh)");
        mask[v].push_back({uint32_t(v), n * n});
        std::sort(mask[v].begin(), mask[v].end());
        for (const auto& [source, w] : mask[v]) { // merged by point
            if (!limit_mask_[v].empty() && limit_mask_[v].back().first == source) limit_mask_[v].back().second += w / (n * (n + 5));
            else limit_mask_[v].push_back({source, w / (n * (n + 5))});
        }
    }
    limit_rest_ = limitOf(cage_);
    for (const glm::dvec3& p : limit_rest_) {
        limit_harmonics_.push_back(realSphericalHarmonics(kShapeDegree, glm::normalize(p - centre_)));
        limit_rest_radius_.push_back(radiusFrom(limit_harmonics_.back()));
    }
    cage_now_ = cage_;
    while (degree_ > 1 && (degree_ + 1) * (degree_ + 1) > int(cage_.size())) --degree_;
}

std::vector<glm::dvec3> ShapeDynamics::limitOf(const std::vector<glm::dvec3>& cage) const {
    std::vector<glm::dvec3> out(cage.size(), glm::dvec3(0.0));
    for (size_t v = 0; v < cage.size(); ++v)
        for (const auto& [source, w] : limit_mask_[v]) out[v] += w * cage[source];
    return out;
}

void ShapeDynamics::moveCage() {
    // Where each limit point goes: moved radially by the modal radius's ratio, and with the centre.
    const glm::dvec3 moved = centre() - centre_;
    std::vector<glm::dvec3> target(cage_.size()), c(cage_.size());
    for (size_t v = 0; v < cage_.size(); ++v) {
        const double ratio = radiusFrom(limit_harmonics_[v]) / limit_rest_radius_[v];
        target[v] = centre_ + moved + (limit_rest_[v] - centre_) * ratio;
        c[v] = centre_ + moved + (cage_[v] - centre_) * ratio; // the first guess: the control point moved alike
    }
    // The cage whose limit points those are: Richardson's iteration c += t - W c (W's eigenvalues
    // lie in (0, 1]; what is left after the first guess is smooth and converges in a few sweeps),
    // from the state alone so that a resumed run moves the same cage.
    for (int sweep = 0; sweep < 500; ++sweep) {
        const std::vector<glm::dvec3> limit = limitOf(c);
        double worst = 0;
        for (size_t v = 0; v < c.size(); ++v) {
            const glm::dvec3 r = target[v] - limit[v];
            c[v] += r;
            worst = std::max(worst, glm::length(r));
        }
        if (worst < 1e-12 * radius_) break;
    }
    cage_now_ = std::move(c);
}

double ShapeDynamics::radiusFrom(const std::vector<double>& y) const {
    double r = radius_;
    for (int k = 0; k < kShapeModes; ++k) {
        if (k >= kDegreeOneBegin && k < kDegreeTwoBegin) r += rest_degree_one_[k - kDegreeOneBegin] * y[size_t(k)];
        else r += amplitude_[size_t(k)] * y[size_t(k)];
    }
    return r;
}

double ShapeDynamics::radiusAlong(glm::dvec3 u) const { return radiusFrom(realSphericalHarmonics(kShapeDegree, glm::normalize(u))); }

glm::dvec3 ShapeDynamics::centre() const { return centre_ + kDegreeOne * glm::dvec3(amplitude_[3], amplitude_[1], amplitude_[2]); }

double ShapeDynamics::volume() const {
    const SphereQuadrature& q = sphereQuadrature();
    double v = 0;
    for (size_t j = 0; j < q.weight.size(); ++j) {
        const double r = radiusFrom(q.harmonics[j]);
        v += r * r * r / 3 * q.weight[j];
    }
    return v;
}

void ShapeDynamics::keepVolume() {
    // Newton on degree 0's amplitude: dV/da0 = integral of r^2 Y_00.
    const SphereQuadrature& q = sphereQuadrature();
    for (int it = 0; it < 8; ++it) {
        double v = 0, dv = 0;
        for (size_t j = 0; j < q.weight.size(); ++j) {
            const double r = radiusFrom(q.harmonics[j]);
            v += r * r * r / 3 * q.weight[j];
            dv += r * r * q.harmonics[j][0] * q.weight[j];
        }
        const double change = (volume_ - v) / dv;
        amplitude_[0] += change;
        if (std::abs(change) < 1e-15 * radius_) break;
    }
}

void ShapeDynamics::squash(double factor) {
    const double across = 1 / std::sqrt(factor);
    const glm::dvec3 scale(across, factor, across), inverse = 1.0 / scale;
    std::vector<ShapeSample> squashed = surface_;
    for (ShapeSample& s : squashed) {
        s.position = centre_ + scale * (s.position - centre_);
        const glm::dvec3 n = inverse * s.normal; // normals take the inverse transpose
        s.area *= glm::length(n);                // det(scale) = 1
        s.normal = glm::normalize(n);
    }
    const std::vector<double> a = project(squashed, centre_, radius_);
    for (int k = kDegreeTwoBegin; k < (degree_ + 1) * (degree_ + 1); ++k) amplitude_[size_t(k)] = a[size_t(k)];
    std::fill(velocity_.begin(), velocity_.end(), 0.0);
    keepVolume();
    moveCage();
}

void ShapeDynamics::poke(glm::dvec3 point, double speed) {
    const glm::dvec3 u = glm::normalize(point - centre());
    const std::vector<double> y = realSphericalHarmonics(kShapeDegree, u);
    // A pressure impulse J f_n Y_k(u) over a cap about u gives mode k the velocity
    // J f_n Y_k(u) / M_k; the surface at u then moves at J sum f_n Y_k(u)^2 / M_k, which is
    // -speed (inwards) for this J. A point's impulse would go mostly to the finest modes (their
    // masses fall as 1 / n, their number grows as 2n + 1): f_n = exp(-n (n + 1) w^2 / 2) spreads
    // it over a cap of kPokeWidth, which the modes resolve.
    FilmMaterial film; // the masses' film term is small: a typical film
    std::vector<double> share(kShapeModes, 0.0);
    double compliance = 0;
    for (int k = kDegreeOneBegin; k < (degree_ + 1) * (degree_ + 1); ++k) {
        const int n = degreeOf(k);
        share[size_t(k)] = std::exp(-0.5 * n * (n + 1) * kPokeWidth * kPokeWidth) * y[size_t(k)] / shapeMode(n, radius_, film).mass;
        compliance += share[size_t(k)] * y[size_t(k)];
    }
    for (int k = kDegreeOneBegin; k < (degree_ + 1) * (degree_ + 1); ++k) velocity_[size_t(k)] += -speed / compliance * share[size_t(k)];
}

void ShapeDynamics::step(double dt, const FilmMaterial& film) {
    for (int n = 1; n <= degree_; ++n) {
        const ShapeMode mode = shapeMode(n, radius_, film);
        for (int k = n * n; k < (n + 1) * (n + 1); ++k) propagate(mode, dt, amplitude_[size_t(k)], velocity_[size_t(k)]);
    }
    keepVolume();
    moveCage();
}

std::vector<double> ShapeDynamics::state() const {
    std::vector<double> out = amplitude_;
    out.insert(out.end(), velocity_.begin(), velocity_.end());
    return out;
}

void ShapeDynamics::setState(const std::vector<double>& state) {
    if (state.size() != 2 * size_t(kShapeModes))
        throw std::invalid_argument("shape dynamics: a state of " + std::to_string(state.size()) + " numbers, not " +
                                    std::to_string(2 * kShapeModes));
    amplitude_.assign(state.begin(), state.begin() + kShapeModes);
    velocity_.assign(state.begin() + kShapeModes, state.end());
    moveCage();
}

} // namespace bubble
