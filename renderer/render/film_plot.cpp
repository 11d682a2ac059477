#include "render/film_plot.h"

#include "render/image_output.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace bubble {

namespace {

constexpr int kLeft = 120, kRight = 30, kTop = 60, kPanelHeight = 200, kGap = 70, kStripHeight = 50;
constexpr float kInk[3] = {0.0f, 0.0f, 0.0f};

void text(OIIO::ImageBuf& image, int x, int y, const std::string& s, int size = 16) {
    // A missing font only loses the labels, never the chart.
    OIIO::ImageBufAlgo::render_text(image, x, y, s, size, "DejaVuSans", kInk);
}

// Paints `table` layer 0 into the rectangle at (x0, y0), cos(theta) = 1 on top.
void paintPanel(OIIO::ImageBuf& image, const FilmLuts& luts, FilmTable table, int x0, int y0,
                int width, int height, float exposure, bool normal_only) {
    for (int y = 0; y < height; ++y) {
        const double cos_theta = normal_only ? 1.0 : 1.0 - double(y) / (height - 1);
        for (int x = 0; x < width; ++x) {
            const double d = luts.params.max_thickness_nm * x / (width - 1);
            const Rgb c = luts.lookup(table, d, cos_theta);
            const float px[3] = {float(c[0]) * exposure, float(c[1]) * exposure, float(c[2]) * exposure};
            image.setpixel(x0 + x, y0 + y, px, 3);
        }
    }
}

void thicknessAxis(OIIO::ImageBuf& image, const FilmLuts& luts, int x0, int y, int width) {
    const double max_d = luts.params.max_thickness_nm;
    const double tick = max_d > 2000 ? 500 : 250;
    for (double d = 0; d <= max_d + 1e-9; d += tick) {
        const int x = x0 + int(std::lround(d / max_d * (width - 1)));
        OIIO::ImageBufAlgo::render_line(image, x, y, x, y + 6, kInk);
        char label[32];
        std::snprintf(label, sizeof label, "%g", d);
        text(image, x - 4 * int(std::string(label).size()), y + 22, label, 14);
    }
}

void cosAxis(OIIO::ImageBuf& image, int x, int y0, int height) {
    for (int k = 0; k <= 4; ++k) {
        const int y = y0 + k * (height - 1) / 4;
        OIIO::ImageBufAlgo::render_line(image, x - 6, y, x, y, kInk);
        char label[16];
        std::snprintf(label, sizeof label, "%.2f", 1.0 - 0.25 * k);
        text(image, x - 44, y + 5, label, 13);
    }
}

} // namespace

void writeFilmPlot(const std::string& path, const FilmLuts& luts, const std::string& caption) {
    const int width = 1024;
    const int total_w = kLeft + width + kRight;
    const int total_h = kTop + 2 * (kPanelHeight + kGap) + kStripHeight + kGap;
    OIIO::ImageBuf image(OIIO::ImageSpec(total_w, total_h, 3, OIIO::TypeDesc::FLOAT));
    const float paper[3] = {1.0f, 1.0f, 1.0f};
    OIIO::ImageBufAlgo::fill(image, paper);

    // The highlight is the light's reflection for unit intensity: a soap film reflects a few
    // percent, so show it brighter; the environment reflectance gets the same exposure.
    double peak = 0;
    for (int column = 0; column < luts.params.thickness_samples; ++column) {
        const Rgb c = luts.lookup(FilmTable::Highlight, luts.thicknessAt(column), 1.0);
        peak = std::max({peak, c[0], c[1], c[2]});
    }
    const float exposure = float(peak > 0 ? 0.9 / peak : 1.0);
    char exposure_text[64];
    std::snprintf(exposure_text, sizeof exposure_text, "(shown x%.1f)", exposure);

    text(image, kLeft, 28, "Thin-film reflection colour: " + caption, 20);
    int y = kTop;
    const char* titles[2] = {"light-source highlight (linear sRGB)", "environment reflectance k_r per channel"};
    const FilmTable tables[2] = {FilmTable::Highlight, FilmTable::Environment};
    for (int p = 0; p < 2; ++p) {
        text(image, kLeft, y - 8, std::string(titles[p]) + " " + exposure_text, 15);
        paintPanel(image, luts, tables[p], kLeft, y, width, kPanelHeight, exposure, false);
        cosAxis(image, kLeft, y, kPanelHeight);
        thicknessAxis(image, luts, kLeft, y + kPanelHeight, width);
        y += kPanelHeight + kGap;
    }
    text(image, kLeft, y - 8, std::string("highlight at normal incidence ") + exposure_text, 15);
    paintPanel(image, luts, FilmTable::Highlight, kLeft, y, width, kStripHeight, exposure, true);
    thicknessAxis(image, luts, kLeft, y + kStripHeight, width);
    text(image, kLeft + width / 2 - 70, y + kStripHeight + 48, "film thickness (nm)", 16);
    text(image, 6, kTop + kPanelHeight / 2 + 5, "cos theta", 14);
    text(image, 6, kTop + 2 * kPanelHeight + kGap - kPanelHeight / 2 + 5, "cos theta", 14);

    std::vector<float> rgb(size_t(total_w) * total_h * 3);
    image.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
    writeRgbImage(path, total_w, total_h, rgb);
}

} // namespace bubble
