// libFuzzer target: any bytes given to the glTF loader and the surface build end in a result
// or an InputError, never a crash, a sanitizer report or a hang.
#include "scene/input_error.h"
#include "subdiv/subdivision_surface.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const bubble::PolygonSoup soup = bubble::loadGltfFromMemory("fuzz.gltf", data, size, "/nonexistent");
        if (soup.positions.size() < 100000 && soup.faces.size() < 100000) {
            bubble::SurfaceOptions options;
            options.isolation_level = 2;
            const auto surface = bubble::buildSubdivisionSurface(soup, "fuzz.gltf", options);
            (void)surface.limit.evaluate(0, 0.5, 0.5);
        }
    } catch (const bubble::InputError&) {
    }
    return 0;
}
