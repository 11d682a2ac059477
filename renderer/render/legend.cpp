#include "render/legend.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

namespace bubble {

void burnLegend(std::vector<float>& rgba, int width, int height, const Legend& legend) {
    const int margin = std::max(6, height / 40), bar_w = std::max(60, width / 3), bar_h = std::max(6, height / 36);
    const int text_size = std::max(9, height / 28);
    const int x0 = margin, y1 = height - margin - text_size - 4, y0 = y1 - bar_h;
    if (x0 + bar_w >= width || y0 - text_size - 4 < 0) return; // too small a frame for one
    auto linear = [](float display) { return std::pow(std::clamp(display, 0.0f, 1.0f), 2.2f); };
    auto put = [&](int x, int y, glm::vec3 c) {
        float* p = &rgba[(size_t(y) * width + x) * 4];
        p[0] = linear(c.r), p[1] = linear(c.g), p[2] = linear(c.b), p[3] = 1.0f;
    };
    // A dark backing, the bar, a light frame round it.
    for (int y = y0 - text_size - 8; y < height - margin + 2; ++y)
        for (int x = x0 - 4; x < x0 + bar_w + 4; ++x) put(x, y, glm::vec3(0.08f));
    for (int x = 0; x < bar_w; ++x) {
        const glm::vec3 c = legend.colour(float(x) / float(bar_w - 1));
        for (int y = y0; y < y1; ++y) put(x0 + x, y, c);
    }
    OIIO::ImageBuf image(OIIO::ImageSpec(width, height, 4, OIIO::TypeDesc::FLOAT), rgba.data());
    const float ink[4] = {0.9f, 0.9f, 0.9f, 1.0f};
    auto text = [&](int x, int y, const std::string& s, OIIO::ImageBufAlgo::TextAlignX align) {
        OIIO::ImageBufAlgo::render_text(image, x, y, s, text_size, "DejaVuSans", ink, align); // no font: no labels
    };
    text(x0, y0 - 4, legend.title, OIIO::ImageBufAlgo::TextAlignX::Left);
    text(x0, y1 + text_size + 2, legend.low, OIIO::ImageBufAlgo::TextAlignX::Left);
    text(x0 + bar_w, y1 + text_size + 2, legend.high, OIIO::ImageBufAlgo::TextAlignX::Right);
}

} // namespace bubble
