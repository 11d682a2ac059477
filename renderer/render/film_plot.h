#pragma once
// A labelled chart of the film tables for people: reflected colour against thickness (across)
// and cos(theta) (down), for the light-source highlight and the environment reflectance, and a
// normal-incidence strip.
#include "film/film_lut.h"

#include <string>

namespace bubble {

// Writes the chart as a PNG; `caption` names the film (index, illuminant).
void writeFilmPlot(const std::string& path, const FilmLuts& luts, const std::string& caption);

} // namespace bubble
