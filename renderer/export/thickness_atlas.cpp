#include "export/thickness_atlas.h"

#include "render/image_output.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bubble {

glm::dvec2 AtlasLayout::uv(int patch, double u, double v) const {
    const double x = double(uint32_t(patch) % columns) * tile() + 1.0 + u * n;
    // Rows of the grid go up in v; the image's rows go down, so each tile is stored flipped.
    const double y = double(uint32_t(patch) / columns) * tile() + 1.0 + (1.0 - v) * n;
    return {x / width, y / height};
}

AtlasLayout atlasLayout(uint32_t patches, uint32_t n) {
    AtlasLayout layout;
    layout.n = n;
    layout.patches = patches;
    layout.columns = std::max(1u, uint32_t(std::ceil(std::sqrt(double(patches)))));
    const uint32_t rows = (patches + layout.columns - 1) / layout.columns;
    layout.width = layout.columns * layout.tile();
    layout.height = std::max(1u, rows) * layout.tile();
    return layout;
}

ThicknessAtlas thicknessAtlas(const FluidGrid& grid, const FluidState& state) {
    ThicknessAtlas atlas;
    atlas.layout = atlasLayout(grid.patches, grid.n);
    const AtlasLayout& l = atlas.layout;
    const size_t texels = size_t(l.width) * l.height;
    atlas.thickness_nm.assign(texels, 0.0f);
    atlas.coverage.assign(texels, 0.0f);
    float lo = std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::lowest();
    double sum = 0;
    const int tile = int(l.tile());
    for (uint32_t p = 0; p < grid.patches; ++p) {
        const int x0 = int(p % l.columns) * tile, y0 = int(p / l.columns) * tile;
        for (int y = -1; y <= int(grid.n); ++y)
            for (int x = -1; x <= int(grid.n); ++x) {
                const float h = std::max(state.cells[grid.index(int(p), x, y)].z, 0.0f);
                const size_t texel = size_t(y0 + (tile - 1 - (y + 1))) * l.width + size_t(x0 + x + 1);
                atlas.thickness_nm[texel] = h;
                atlas.coverage[texel] = 1.0f;
                lo = std::min(lo, h);
                hi = std::max(hi, h);
                sum += h;
            }
    }
    atlas.min_nm = grid.patches ? lo : 0.0f;
    atlas.max_nm = grid.patches ? hi : 0.0f;
    atlas.mean_nm = grid.patches ? sum / (double(grid.patches) * tile * tile) : 0.0;
    return atlas;
}

std::vector<unsigned char> iridescencePng(const ThicknessAtlas& atlas, double min_nm, double max_nm, int bits) {
    const double top = bits == 16 ? 65535.0 : 255.0;
    const double span = max_nm > min_nm ? max_nm - min_nm : 1.0;
    std::vector<uint16_t> pixels(atlas.thickness_nm.size() * 4);
    for (size_t i = 0; i < atlas.thickness_nm.size(); ++i) {
        const double g = std::clamp((atlas.thickness_nm[i] - min_nm) / span, 0.0, 1.0);
        const auto value = uint16_t(std::lround(g * top));
        pixels[4 * i] = pixels[4 * i + 1] = pixels[4 * i + 2] = value;
        pixels[4 * i + 3] = uint16_t(std::lround(double(atlas.coverage[i]) * top));
    }
    return encodePng("thickness atlas", int(atlas.layout.width), int(atlas.layout.height), 4, bits, pixels);
}

} // namespace bubble
