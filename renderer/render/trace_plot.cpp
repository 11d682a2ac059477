#include "render/trace_plot.h"

#include "render/image_output.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bubble {

namespace {

constexpr int kWidth = 900, kLeft = 110, kRight = 30, kTop = 50, kPanelHeight = 170, kGap = 60;
constexpr float kInk[3] = {0.0f, 0.0f, 0.0f};
constexpr float kGrid[3] = {0.85f, 0.85f, 0.85f};
constexpr float kCurves[][3] = {{0.12f, 0.35f, 0.75f}, {0.85f, 0.35f, 0.1f}, {0.15f, 0.6f, 0.25f}};

void text(OIIO::ImageBuf& image, int x, int y, const std::string& s, int size, const float* colour = kInk) {
    OIIO::ImageBufAlgo::render_text(image, x, y, s, size, "DejaVuSans", colour); // no font: no labels
}

std::string label(double v) {
    char t[32];
    std::snprintf(t, sizeof t, "%.4g", v);
    return t;
}

void line(OIIO::ImageBuf& image, double x0, double y0, double x1, double y1, const float* colour) {
    const int steps = int(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
    for (int k = 0; k <= steps; ++k) {
        const double t = double(k) / steps;
        const int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
        for (int d = 0; d < 2; ++d) image.setpixel(x, y + d, colour, 3);
    }
}

} // namespace

void writeTracePlot(const std::string& path, const std::vector<double>& time_s, const std::vector<TraceSeries>& panels) {
    const int height = kTop + int(panels.size()) * (kPanelHeight + kGap) + 10;
    const int plot_w = kWidth - kLeft - kRight;
    OIIO::ImageBuf image(OIIO::ImageSpec(kWidth, height, 3, OIIO::TypeDesc::FLOAT));
    const float white[3] = {1, 1, 1};
    OIIO::ImageBufAlgo::fill(image, white);
    const double t0 = time_s.empty() ? 0 : time_s.front(), t1 = time_s.empty() ? 1 : std::max(time_s.back(), t0 + 1e-9);
    text(image, kLeft, 30, "bubble simulate: trace", 20);
    for (size_t p = 0; p < panels.size(); ++p) {
        const TraceSeries& panel = panels[p];
        const int y0 = kTop + int(p) * (kPanelHeight + kGap) + 20;
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& curve : panel.values)
            for (double v : curve)
                if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
        if (!(lo <= hi) || (lo == 0 && hi == 0)) lo = 0, hi = 1; // nothing, or a figure that stayed 0 (no burst)
        // A figure kept to a millionth (the volume, the surfactant) is drawn as the constant it is,
        // mid-panel, not as its rounding magnified.
        else if (hi - lo <= 1e-6 * std::max(std::abs(lo), std::abs(hi))) lo -= 0.5 * std::abs(lo), hi += 0.5 * std::abs(hi);
        else { // a margin, so that no curve lies on the panel's border, and none below 0 for a figure that is not
            const double margin = 0.05 * (hi - lo);
            lo = lo >= 0 ? std::max(0.0, lo - margin) : lo - margin;
            hi += margin;
        }
        auto px = [&](double t) { return kLeft + (t - t0) / (t1 - t0) * plot_w; };
        auto py = [&](double v) { return y0 + kPanelHeight - (v - lo) / (hi - lo) * kPanelHeight; };
        for (int k = 0; k <= 4; ++k) { // value grid and labels
            const double v = lo + (hi - lo) * k / 4;
            line(image, kLeft, py(v), kLeft + plot_w, py(v), kGrid);
            text(image, 8, int(py(v)) + 5, label(v), 12);
        }
        for (int k = 0; k <= 5; ++k) {
            const double t = t0 + (t1 - t0) * k / 5;
            text(image, int(px(t)) - 12, y0 + kPanelHeight + 18, label(t), 12);
        }
        line(image, kLeft, y0, kLeft, y0 + kPanelHeight, kInk);
        line(image, kLeft, y0 + kPanelHeight, kLeft + plot_w, y0 + kPanelHeight, kInk);
        text(image, kLeft + 4, y0 - 6, panel.title, 15);
        text(image, kLeft + plot_w - 90, y0 + kPanelHeight + 36, "time (s)", 13);
        for (size_t c = 0; c < panel.values.size(); ++c) {
            const float* colour = kCurves[c % std::size(kCurves)];
            const auto& v = panel.values[c];
            for (size_t k = 1; k < v.size() && k < time_s.size(); ++k)
                if (std::isfinite(v[k - 1]) && std::isfinite(v[k])) line(image, px(time_s[k - 1]), py(v[k - 1]), px(time_s[k]), py(v[k]), colour);
            if (c < panel.names.size()) text(image, kLeft + 300 + int(c) * 150, y0 - 6, panel.names[c], 13, colour);
        }
    }
    std::vector<float> rgb(size_t(kWidth) * height * 3);
    image.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
    writeRgbImage(path, kWidth, height, rgb);
}

} // namespace bubble
