#pragma once
// `simulate --trace-plot`: the trace's figures as labelled curves against simulated time, one
// panel each, units on the axes.
#include <string>
#include <vector>

namespace bubble {

struct TraceSeries {
    std::string title; // the panel's, with its unit: "kinetic energy (J)"
    std::vector<std::string> names;          // one per curve
    std::vector<std::vector<double>> values; // one per curve, a value per time
};

void writeTracePlot(const std::string& path, const std::vector<double>& time_s, const std::vector<TraceSeries>& panels);

} // namespace bubble
