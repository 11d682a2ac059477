#pragma once
// The compiled shaders, built into the library (shaders/CMakeLists.txt generates the table).
#include <cstddef>

namespace bubble::vk {

struct EmbeddedShader {
    const char* name; // the source path under shaders/ without ".glsl", e.g. "test/fill.comp"
    const unsigned char* begin;
    const unsigned char* end;
};
extern const EmbeddedShader kEmbeddedShaders[];
extern const size_t kEmbeddedShaderCount;

} // namespace bubble::vk
