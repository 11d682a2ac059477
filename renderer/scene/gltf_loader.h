#pragma once
// glTF 2.0 (.gltf with external or data-URI buffers, and .glb) to a polygon soup in world
// space. Every index and byte range is checked before data is read: tinygltf itself does not.
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace bubble {

class MeshRig;

struct SoupFace {
    std::vector<uint32_t> corners; // indices into positions, counter-clockwise
    bool from_triangulation;       // a triangle an exporter made: may pair up into a quad
};

// A film of the scene: one mesh node (all of a file's meshes where it has no nodes).
struct SoupFilm {
    int node = -1; // glTF node index; -1 for a file without nodes
    std::string name;
};

struct PolygonSoup {
    std::vector<glm::dvec3> positions; // world space (node transforms applied)
    std::vector<SoupFace> faces;
    // The films in node order (nodes whose extras.bubble says "prop": true are left out, and
    // so are their faces), and the film each face belongs to.
    std::vector<SoupFilm> films;
    std::vector<uint32_t> face_film;
    int meshes = 0;     // mesh instances placed by nodes
    int primitives = 0;
    // What moves the positions over time (animated nodes, morph targets, skins); null for a
    // still mesh. `positions` are its rest pose.
    std::shared_ptr<const MeshRig> rig;
};

// What a glTF file may make bubble read. A scene is often someone else's file: its buffer
// and image URIs stay inside the scene's folder unless allowed otherwise.
struct GltfReadOptions {
    bool allow_outside_uris = false;
    uint64_t max_file_bytes = uint64_t(2) << 30; // the scene file and each file it names
};

// Throws InputError naming the file and the glTF object on any problem.
PolygonSoup loadGltf(const std::string& path, const GltfReadOptions& options = {});
// The same from bytes in memory (the fuzz target's entry); `name` is used in messages and
// `base_dir` resolves external buffers.
PolygonSoup loadGltfFromMemory(const std::string& name, const unsigned char* data, size_t size,
                               const std::string& base_dir, const GltfReadOptions& options = {});

} // namespace bubble
