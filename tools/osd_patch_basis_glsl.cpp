// Build-time generator: writes OpenSubdiv's patch-basis GLSL (the same basis functions the CPU
// Far::PatchTable evaluates) with the defines our Vulkan compute shaders need.
#include <opensubdiv/osd/glslPatchShaderSource.h>

#include <cstdio>
#include <fstream>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: osd_patch_basis_glsl OUT.glsl\n");
        return 2;
    }
    std::ofstream out(argv[1]);
    out << "// Generated at build time from OpenSubdiv::Osd::GLSLPatchShaderSource; do not edit.\n"
           "#ifndef BUBBLE_OSD_PATCH_BASIS_GLSL\n#define BUBBLE_OSD_PATCH_BASIS_GLSL\n"
           "#define OSD_PATCH_BASIS_GLSL\n"
        << OpenSubdiv::Osd::GLSLPatchShaderSource::GetPatchBasisShaderSource() << "\n#endif\n";
    return out ? 0 : 1;
}
