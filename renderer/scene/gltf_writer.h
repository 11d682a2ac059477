#pragma once
// The .glb container, and a minimal writer for generated meshes (benchmarks, tests): one
// triangle-list primitive with float positions and 32-bit indices.
#include "scene/gltf_loader.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace bubble {

// A .glb file's bytes: the JSON chunk and the binary chunk, each padded to 4 bytes.
std::string glbBytes(std::string json, std::string bin);

void writeGlb(const std::string& path, const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices);

// A torus of `around` x `tube` quads, triangulated in pairs: a closed genus-1 test mesh.
void makeTorusMesh(int around, int tube, std::vector<glm::vec3>& positions, std::vector<uint32_t>& indices);
// The same as the soup the glTF loader would make of it (tests build surfaces from it directly).
PolygonSoup makeTorusSoup(int around, int tube);

} // namespace bubble
