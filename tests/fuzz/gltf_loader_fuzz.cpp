// libFuzzer target: any bytes given to the scene reader (geometry and settings), the surface
// build or the checkpoint reader end in a result or an InputError, never a crash, a sanitizer
// report or a hang. Input that starts like a checkpoint goes to the checkpoint reader.
#include "fluid/fluid_state.h"
#include "scene/input_error.h"
#include "scene/scene_settings.h"
#include "subdiv/subdivision_surface.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        if (size >= 4 && std::memcmp(data, "BUBF", 4) == 0) {
            bubble::CheckpointInfo expected;
            expected.patches = 6;
            expected.resolution = 16;
            (void)bubble::parseFluidState("fuzz.bin", std::string(reinterpret_cast<const char*>(data), size), expected);
            return 0;
        }
        const bubble::SceneFile scene = bubble::sceneFileFromMemory("fuzz.gltf", data, size, "/nonexistent");
        if (scene.soup.positions.size() < 100000 && scene.soup.faces.size() < 100000) {
            bubble::SurfaceOptions options;
            options.isolation_level = 2;
            const auto surface = bubble::buildSubdivisionSurface(scene.soup, "fuzz.gltf", options);
            (void)surface.limit.evaluate(0, 0.5, 0.5);
        }
    } catch (const bubble::InputError&) {
    }
    return 0;
}
