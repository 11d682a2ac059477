#include "film/thin_film.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bubble {

FresnelAmplitudes fresnelAirFilm(double cos_i, double ior) {
    cos_i = std::clamp(cos_i, 0.0, 1.0);
    const double sin_i2 = 1.0 - cos_i * cos_i;
    const double sin_t2 = sin_i2 / (ior * ior); // Snell: sin t = sin i / n, never total reflection
    const double cos_t = std::sqrt(1.0 - sin_t2);
    FresnelAmplitudes a;
    a.rs = (cos_i - ior * cos_t) / (cos_i + ior * cos_t);
    a.rp = (ior * cos_i - cos_t) / (ior * cos_i + cos_t);
    a.cos_t = cos_t;
    return a;
}

double filmPhase(double thickness_nm, double wavelength_nm, double ior, double cos_t) {
    return 4.0 * std::numbers::pi * ior * thickness_nm * cos_t / wavelength_nm;
}

FilmReflectance filmReflectance(double thickness_nm, double cos_i, double wavelength_nm, double ior) {
    const FresnelAmplitudes a = fresnelAirFilm(cos_i, ior);
    const double cos_delta = std::cos(filmPhase(thickness_nm, wavelength_nm, ior, a.cos_t));
    return {airyReflectance(a.rs, cos_delta), airyReflectance(a.rp, cos_delta)};
}

} // namespace bubble
