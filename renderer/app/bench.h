#pragma once
// The benchmark runner: each figure is the median of repeated runs after a warm-up.
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace bubble {

namespace vk {
class Context;
}

struct BenchFigure {
    std::string name; // "vk.empty_dispatch_us"
    double value;     // median
    std::string unit;
    int runs;
};

// Runs `sample` `warmup` times unmeasured, then `runs` times; returns the median of what it returned.
double medianOf(int warmup, int runs, const std::function<double()>& sample);

// A group of figures that share their set-up; `names` lets --filter skip a group unbuilt.
struct BenchGroup {
    std::vector<std::string> names;
    std::function<std::vector<BenchFigure>(const std::shared_ptr<vk::Context>&)> run; // the simulations' shared device
};

std::vector<BenchGroup> allBenchmarks();

} // namespace bubble
