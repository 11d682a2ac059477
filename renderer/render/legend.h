#pragma once
// A debug view's legend burnt into a frame: a colour bar with its title and the values at its
// ends, bottom left, in linear RGBA (the frame's own encoding follows).
#include <glm/glm.hpp>

#include <functional>
#include <string>
#include <vector>

namespace bubble {

struct Legend {
    std::string title;       // "thickness (nm)"
    std::string low, high;   // the values at the bar's ends
    std::function<glm::vec3(float)> colour; // display colour at t in [0, 1]
};

void burnLegend(std::vector<float>& rgba, int width, int height, const Legend& legend);

} // namespace bubble
