// `bubble mesh FILE`: what a glTF base mesh becomes, as JSON, and optionally the limit surface.
#include "app/commands.h"
#include "app/output_files.h"
#include "app/scene_setup.h"
#include "base/atomic_file.h"
#include "export/film_gltf.h"
#include "export/film_mesh.h"
#include "scene/input_error.h"
#include "scene/mesh_rig.h"
#include "scene/setting_ranges.h"
#include "subdiv/subdivision_surface.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace bubble {

namespace {

const CommandSpec kMeshSpec{
    "mesh",
    "FILE [--obj OUT.obj] [--tessellation N]",
    "Load a glTF base mesh (.gltf or .glb) and print a JSON summary of what bubble makes of it:\n"
    "counts before the uniform Catmull-Clark step (faces, quads, triangles, ngons), and of the\n"
    "all-quad cage the fluid runs on (patches, boundary and non-manifold edges, extraordinary\n"
    "vertices, components, Euler characteristic).",
    {
        {"--obj", "OUT.obj", "also write the limit surface, tessellated on the GPU, as Wavefront OBJ"},
        {"--tessellation", "N", "quads per patch side in the OBJ (default 8)"},
        {"--isolation", "N", "adaptive refinement depth (default 3)"},
        {"--animation", "NAME|INDEX|none", "the OBJ's pose: the mesh as this animation moves it (default the file's first that moves it)"},
        {"--time", "S", "...this many seconds into it, played in a loop (default 0)"},
        allowOutsideUrisOption(),
        maxMemoryOption(),
    },
    1};

// Quads of the tessellated limit surface, written atomically.
void writeObj(const std::string& path, const std::vector<LimitPoint>& points, int patches, int n) {
    std::ostringstream out;
    out << "# bubble: Catmull-Clark limit surface, " << patches << " patches, " << n << "x" << n << " quads each\n";
    for (const auto& p : points) out << "v " << p.position.x << " " << p.position.y << " " << p.position.z << "\n";
    for (const glm::dvec3& nn : limitNormals(points, n)) out << "vn " << nn.x << " " << nn.y << " " << nn.z << "\n";
    const int side = n + 1;
    for (int patch = 0; patch < patches; ++patch)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const int a = patch * side * side + j * side + i + 1; // OBJ counts from 1
                const int b = a + 1, c = a + side + 1, d = a + side;
                out << "f " << a << "//" << a << " " << b << "//" << b << " " << c << "//" << c << " " << d << "//" << d << "\n";
            }
    writeFileAtomically(path, out.str());
}

} // namespace

int runMesh(const Arguments& arguments) {
    const ParsedArgs args = parseArgs(kMeshSpec, arguments);
    checkDeviceOptions(args);
    if (args.has("--help")) {
        std::fputs(helpText(kMeshSpec).c_str(), stdout);
        return kExitOk;
    }
    if (args.positionals().empty()) throw UsageError("mesh: a glTF FILE is required");
    const std::string path = args.positionals()[0];
    const int tessellation = int(args.integer("--tessellation", 8, 1, 256));
    SurfaceOptions options;
    options.isolation_level = int(args.integer("--isolation", 3, 1, 10));

    OutputFiles files;
    files.input("the mesh", path);
    if (auto obj = args.get("--obj")) files.output("--obj", *obj, {".obj"});
    GltfReadOptions read_options;
    read_options.allow_outside_uris = args.has("--allow-outside-uris");
    const PolygonSoup soup = loadGltf(path, read_options);
    const BaseMesh base = buildBaseMesh(soup, path);
    const QuadCage cage = makeQuadCage(base, path); // rejects non-manifold meshes with their first bad edge
    const std::optional<size_t> animation = chooseAnimation(soup.rig.get(), args.get("--animation"), path);
    const double seconds = args.number("--time", 0.0);
    if (!args.has("--obj"))
        for (const char* flag : {"--animation", "--time"})
            if (args.has(flag)) std::fprintf(stderr, "bubble: warning: %s poses the OBJ: without --obj it does nothing\n", flag);
    if (args.has("--time") && args.has("--obj") && !animation)
        std::fprintf(stderr, "bubble: warning: --time: %s\n", soup.rig ? "--animation none is the rest pose" : "nothing in the mesh moves");
    if (!(seconds >= 0 && seconds <= 1e6)) throw UsageError("--time: " + settingNumber(seconds) + " is outside [0, 1e6] s");
    std::vector<std::vector<uint32_t>> faces;
    for (const auto& q : cage.quads) faces.push_back({q[0], q[1], q[2], q[3]});
    const MeshTopology topology = analyseTopology(cage.positions.size(), faces);

    nlohmann::json summary = {
        {"file", path},
        {"vertices", base.positions.size()},
        {"faces", base.faces.size()},
        {"quads", base.quads},
        {"triangles", base.triangles},
        {"ngons", base.ngons},
        {"refined_to_quads", cage.refined},
        {"patches", cage.quads.size()},
        {"boundary_edges", topology.boundary_edges},
        {"non_manifold_edges", topology.non_manifold_edges},
        {"extraordinary_vertices", topology.extraordinary_vertices},
        {"components", topology.components},
        {"euler_characteristic", topology.euler_characteristic},
        {"gltf_meshes", soup.meshes},
        {"gltf_primitives", soup.primitives},
        {"animations", nlohmann::json::array()},
    };
    if (soup.rig)
        for (const MeshAnimation& a : soup.rig->animations())
            summary["animations"].push_back({{"name", a.name}, {"duration_s", a.duration}, {"mesh_channels", a.channels}});
    if (const auto film = readIridescenceThickness(path, read_options.allow_outside_uris)) {
        // A film exported by `bubble export`, read back.
        double sum = 0, lo = film->thickness_nm.empty() ? 0 : 1e300, hi = film->thickness_nm.empty() ? 0 : -1e300;
        for (float h : film->thickness_nm) sum += h, lo = std::min(lo, double(h)), hi = std::max(hi, double(h));
        summary["iridescence_thickness"] = {
            {"range_nm", {film->minimum_nm, film->maximum_nm}},
            {"texture", {film->width, film->height}},
            {"bits", film->bits},
            {"covered_texels", film->thickness_nm.size()},
            {"min_nm", lo},
            {"max_nm", hi},
            {"mean_nm", film->thickness_nm.empty() ? 0.0 : sum / double(film->thickness_nm.size())}};
    }
    if (auto obj = args.get("--obj")) {
        // Each OBJ vertex is also about 80 bytes of text.
        MemoryEstimate{0, 0, uint64_t(cage.quads.size()) * (tessellation + 1) * (tessellation + 1) * 2}.check(maxMemoryBytes(args), flagName);
        LimitSurface surface(cage.positions, cage.quads, path, options);
        if (soup.rig) {
            surface.setCagePositions(cage.positionsFrom(base.positionsFrom(soup.rig->positionsAt(animation, seconds))));
            summary["obj_pose"] = {{"animation", animation ? nlohmann::json(soup.rig->animations()[*animation].name) : nullptr},
                                   {"time_s", seconds}};
        }
        vk::Context context(contextOptions(args));
        const auto points = tessellatedLimitPoints(context, surface, tessellation);
        requireNoValidationErrors(context);
        writeObj(*obj, points, surface.patchCount(), tessellation);
        summary["obj"] = *obj;
    }
    std::printf("%s\n", summary.dump(2).c_str());
    return kExitOk;
}

} // namespace bubble
