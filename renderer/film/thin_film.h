#pragma once
// Reflectance of a lossless soap film in air: Fresnel amplitudes at the air/film interface and
// the Airy sum over all internal reflections (method.md section 4, with its two corrections to
// the seed: the factor 2 on r^2 cos(delta), the 1/2 between polarisations, and the refracted
// angle inside the film in the phase).
namespace bubble {

inline constexpr double kDefaultFilmIor = 1.33;

struct FresnelAmplitudes {
    double rs;        // s (TE) amplitude reflectance, air -> film
    double rp;        // p (TM) amplitude reflectance, air -> film
    double cos_t;     // cosine of the refraction angle inside the film
};

// `cos_i` is the cosine of the incidence angle in air, in [0, 1]; `ior` the film's index (> 1).
FresnelAmplitudes fresnelAirFilm(double cos_i, double ior);

// Airy energy reflectance for one polarisation: R = 2r^2(1 - cos d) / (1 + r^4 - 2r^2 cos d),
// with the denominator written as (1 - r^2)^2 + 2r^2(1 - cos d) so it stays accurate near
// cos d = 1 and is zero only for |r| = 1 with no film, where R = 0.
inline double airyReflectance(double r, double cos_delta) {
    const double r2 = r * r;
    const double numerator = 2.0 * r2 * (1.0 - cos_delta);
    const double denominator = (1.0 - r2) * (1.0 - r2) + numerator;
    return denominator > 0.0 ? numerator / denominator : 0.0;
}

// Phase difference between successive reflected waves: 4 pi n d cos(theta_t) / lambda.
double filmPhase(double thickness_nm, double wavelength_nm, double ior, double cos_t);

struct FilmReflectance {
    double rs; // energy reflectance, s
    double rp; // energy reflectance, p
    double unpolarised() const { return 0.5 * (rs + rp); } // k_r
    double transmittance() const { return 1.0 - unpolarised(); }
};

FilmReflectance filmReflectance(double thickness_nm, double cos_i, double wavelength_nm,
                                double ior = kDefaultFilmIor);

} // namespace bubble
