#pragma once
// The film as a glTF 2.0 binary (.glb) that Blender, three.js, Babylon.js and Filament read:
// the tessellated limit surface, a material with KHR_materials_iridescence whose thickness
// texture is the thickness atlas, KHR_materials_transmission and a thin-walled
// KHR_materials_volume so the film is see-through, and the scene's camera and sun
// (KHR_lights_punctual).
#include "export/film_mesh.h"

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace bubble {

struct FilmExportView {
    glm::vec3 camera_position{0, 0, 4};
    glm::vec3 camera_forward{0, 0, -1}; // unit
    float yfov = 0.75f;                 // radians
    float aspect = 16.0f / 9.0f;
    std::optional<glm::vec3> sun_direction; // towards the light
    float sun_intensity = 1.0f;             // lux, as KHR_lights_punctual takes a directional light
};

struct FilmTexture {
    std::vector<unsigned char> png; // iridescencePng
    double thickness_min_nm = 0;    // what green 0 and 1 mean
    double thickness_max_nm = 0;
};

// `texture` absent: the mesh alone (for packages that drive their own thin-film shader).
std::string filmGlb(const FilmMesh& mesh, double film_ior, const FilmTexture* texture, const FilmExportView& view);

// One frame of an exported sequence: the state's thickness atlas (returned through `atlas`),
// its texture spanning the frame's range in whole nanometres, and the .glb around it.
std::string filmFrameGlb(const FilmMesh& mesh, const FluidGrid& grid, const FluidState& state, double film_ior,
                         const FilmExportView& view, int texture_bits, ThicknessAtlas& atlas, FilmTexture& texture);

// The thickness a glTF file's first KHR_materials_iridescence thickness texture holds (an
// embedded image, as filmGlb writes it), read back: per texel in nm, where alpha is above 0.
struct IridescenceThickness {
    double minimum_nm = 0, maximum_nm = 0; // the material's range
    int width = 0, height = 0, bits = 0;
    std::vector<float> thickness_nm; // covered texels only
};
// Nothing where the file has no such texture; throws InputError naming the file and the object
// where the texture is there but broken.
std::optional<IridescenceThickness> readIridescenceThickness(const std::string& path, bool allow_outside_uris);

} // namespace bubble
