// `bubble export`: the simulated film as glTF (.glb per frame, KHR_materials_iridescence with a
// thickness texture), thickness maps for compositing packages, and the UV'd mesh once.
#include "app/commands.h"
#include "app/output_files.h"
#include "app/scene_setup.h"
#include "base/atomic_file.h"
#include "base/file_names.h"
#include "export/film_gltf.h"
#include "export/film_mesh.h"
#include "export/thickness_atlas.h"
#include "render/image_output.h"
#include "simulation/simulation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace bubble {

namespace {

const CommandSpec kExportSpec{
    "export",
    "[SCENE] --out PATTERN.glb [options]",
    "Simulate the film as `render` does and write each frame as a glTF binary: the limit surface\n"
    "tessellated (welded across patch edges, normals, one UV set into a patch atlas; each frame\n"
    "its own mesh where an animation or shape dynamics moves it), a material with\n"
    "KHR_materials_iridescence whose thickness texture is the film, see-through\n"
    "(KHR_materials_transmission, thin-walled KHR_materials_volume), and the scene's camera and\n"
    "sun. Blender (4.2+), three.js, Babylon.js and Filament read it. Prints a JSON summary.",
    withOptions(withOptions(frameSequenceOptions(), physicsOptions()), {
        {"--out", "PATTERN.glb", "output file per frame; %04d takes the frame number (default out/film_%04d.glb)"},
        {"--tessellation", "N", "quads per patch side of the exported mesh (default 16)"},
        {"--texture-bits", "8|16", "bits of the thickness texture's channels (default 16)"},
        {"--thickness-maps", "PATTERN", "also per frame the atlas alone: .exr (32-bit float channel 'thickness', nm) "
                                        "or .png (16-bit grey, 0.1 nm a step)"},
        {"--mesh-out", "FILE", "also the UV'd mesh once, without film: .glb or .obj"},
        allowOutsideUrisOption(),
        maxMemoryOption(),
    }),
    1};

// Thickness maps step by 0.1 nm in a 16-bit PNG: 0 to 6553.5 nm.
constexpr double kPngMapNmPerStep = 0.1;

// Returns the fraction of its texels clipped at the PNG's 6553.5 nm (0 for an EXR).
double writeThicknessMap(const std::string& path, const ThicknessAtlas& atlas, const std::string& scene, double time_s) {
    const AtlasLayout& l = atlas.layout;
    if (lowerExtension(path) == ".exr") {
        writeExrChannels(path, int(l.width), int(l.height), {"thickness"}, atlas.thickness_nm,
                         {{"bubble:units", "nm"}, {"bubble:scene", scene}, {"bubble:time_s", std::to_string(time_s)}}, true);
        return 0.0;
    }
    std::vector<uint16_t> grey(atlas.thickness_nm.size());
    size_t clipped = 0;
    for (size_t i = 0; i < grey.size(); ++i) {
        const double steps = atlas.thickness_nm[i] / kPngMapNmPerStep;
        clipped += steps > 65535.0;
        grey[i] = uint16_t(std::lround(std::clamp(steps, 0.0, 65535.0)));
    }
    const auto png = encodePng(path, int(l.width), int(l.height), 1, 16, grey);
    writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
    return grey.empty() ? 0.0 : double(clipped) / double(grey.size());
}

void writeObjWithUvs(const std::string& path, const FilmMesh& mesh) {
    std::ostringstream out;
    out << "# bubble: film mesh, texture coordinates into the thickness atlas\n";
    for (const auto& p : mesh.positions) out << "v " << p.x << " " << p.y << " " << p.z << "\n";
    // OBJ's texture origin is the bottom-left, glTF's the top-left.
    for (const auto& t : mesh.uvs) out << "vt " << t.x << " " << 1.0f - t.y << "\n";
    for (const auto& n : mesh.normals) out << "vn " << n.x << " " << n.y << " " << n.z << "\n";
    for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
        out << "f";
        for (size_t c = 0; c < 3; ++c) {
            const uint32_t v = mesh.indices[k + c] + 1;
            out << " " << v << "/" << v << "/" << v;
        }
        out << "\n";
    }
    writeFileAtomically(path, out.str());
}

} // namespace

int runExport(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kExportSpec, arguments);
    if (args.has("--help")) {
        std::fputs(helpText(kExportSpec).c_str(), stdout);
        return kExitOk;
    }
    FrameSequence sequence = frameSequence(args);
    const int frames = sequence.frames;
    const std::string pattern = args.getOr("--out", "out/film_%04d.glb");
    const std::string scene = args.positionals().empty() ? std::string(BUBBLE_DEFAULT_SCENE) : args.positionals()[0];
    OutputFiles files;
    files.input("the scene", scene);
    files.pattern("--out", pattern, sequence.first_number, frames, {".glb"});
    const auto maps = args.get("--thickness-maps");
    if (maps) files.pattern("--thickness-maps", *maps, sequence.first_number, frames, {".exr", ".png"});
    const auto mesh_out = args.get("--mesh-out");
    if (mesh_out) files.output("--mesh-out", *mesh_out, {".glb", ".obj"});
    const uint32_t tessellation = uint32_t(args.integer("--tessellation", 16, 1, 128));
    const int texture_bits = int(args.integer("--texture-bits", 16, 8, 16));
    if (texture_bits != 8 && texture_bits != 16) throw UsageError("--texture-bits: must be 8 or 16");

    SimulationSettings simulation = simulationSettings(args, scene);
    simulation.default_resolution = kSequenceResolution;
    simulation.burst = false; // the flow alone: a film that thins is exported as it is
    simulation.image_pixels = [](uint32_t patches, uint32_t resolution) {
        const AtlasLayout layout = atlasLayout(patches, resolution);
        return uint64_t(layout.width) * layout.height;
    };
    simulation.tessellation = tessellation;
    Simulation sim(std::move(simulation));
    const SceneSettings& scene_settings = sim.scene();
    sequence.followFps(sim.params().dt);
    const AtlasLayout atlas_layout = atlasLayout(sim.grid().patches, sim.params().resolution);
    const FilmMesh& mesh = sim.exportMesh(tessellation);
    const FilmExportView view = sim.exportView();
    if (mesh_out) {
        if (lowerExtension(*mesh_out) == ".obj") writeObjWithUvs(*mesh_out, mesh);
        else writeFileAtomically(*mesh_out, filmGlb(mesh, scene_settings.film_ior, nullptr, view));
    }

    sim.step(sequence.prewarm);
    nlohmann::json last;
    double maps_clipped = 0; // the largest fraction of a PNG map's texels past its range
    for (int frame = 0; frame < frames; ++frame) {
        if (frame > 0) sim.step(sequence.steps_per_frame);
        sim.checkFlow();
        const FluidState state = sim.state();
        const double time_s = state.time;
        ThicknessAtlas atlas;
        FilmTexture texture;
        writeFileAtomically(framePath(pattern, sequence.first_number + frame), sim.exportGlb(state, tessellation, texture_bits, &atlas, &texture));
        if (maps) maps_clipped = std::max(maps_clipped, writeThicknessMap(framePath(*maps, sequence.first_number + frame), atlas, scene, time_s));
        last = {{"file", framePath(pattern, sequence.first_number + frame)},
                {"time_s", time_s},
                {"thickness_min_nm", atlas.min_nm},
                {"thickness_max_nm", atlas.max_nm},
                {"thickness_mean_nm", atlas.mean_nm},
                {"texture_range_nm", {texture.thickness_min_nm, texture.thickness_max_nm}}};
        requireNoValidationErrors(*sim.context());
    }
    const nlohmann::json summary = {{"frames", frames},
                                    {"pattern", pattern},
                                    {"vertices", mesh.positions.size()},
                                    {"distinct_positions", mesh.distinct_positions},
                                    {"triangles", mesh.indices.size() / 3},
                                    {"atlas", {atlas_layout.width, atlas_layout.height}},
                                    {"texture_bits", texture_bits},
                                    {"thickness_map_clipped_fraction", maps_clipped},
                                    {"last_frame", last}};
    if (maps_clipped > 0)
        std::fprintf(stderr, "bubble: warning: --thickness-maps: a PNG map holds at most %.1f nm (0.1 nm a step); up to %.1f%% of a "
                             "frame's texels are thicker and hold that (an .exr map keeps every value)\n",
                     65535 * kPngMapNmPerStep, 100 * maps_clipped);
    std::printf("%s\n", summary.dump(2).c_str());
    return kExitOk;
}

} // namespace bubble
