#pragma once
// The film's thickness as one texture: every patch's fluid grid, ghost ring included, as a
// tile of (n + 2) x (n + 2) texels. The ring is the gutter: it holds what the neighbouring
// patches hold there, so bilinear filtering across a tile's edge meets the neighbour's value
// and shows no seam.
#include "fluid/fluid_grid.h"
#include "fluid/fluid_state.h"

#include <glm/glm.hpp>

#include <vector>

namespace bubble {

struct AtlasLayout {
    uint32_t n = 0;        // cells per patch side
    uint32_t patches = 0;
    uint32_t columns = 0;  // tiles per row
    uint32_t width = 0, height = 0;

    uint32_t tile() const { return n + 2; }
    // Texture coordinates (glTF: origin top-left, v down) of parameter point (u, v) of a patch:
    // cell centre (i + 1/2) / n lands on its texel's centre.
    glm::dvec2 uv(int patch, double u, double v) const;
};

AtlasLayout atlasLayout(uint32_t patches, uint32_t n);

// Per texel: thickness in nm, and coverage (1 where there is film; 0 in the unused tiles past
// the last patch), row-major from the top-left.
struct ThicknessAtlas {
    AtlasLayout layout;
    std::vector<float> thickness_nm;
    std::vector<float> coverage;
    float min_nm = 0, max_nm = 0; // over the covered texels
    double mean_nm = 0;
};

ThicknessAtlas thicknessAtlas(const FluidGrid& grid, const FluidState& state);

// The atlas as glTF's KHR_materials_iridescence reads it: green = (h - min) / (max - min),
// alpha = coverage, red and blue as green (a grey image people can look at), 8 or 16 bits.
std::vector<unsigned char> iridescencePng(const ThicknessAtlas& atlas, double min_nm, double max_nm, int bits);

} // namespace bubble
