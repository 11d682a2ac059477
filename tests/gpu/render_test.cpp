// The bubble pass on lavapipe: golden images of two scenes (fixed seed and steps, a tolerance,
// actual and diff images written on failure; scripts/approve_goldens.sh accepts new ones), and
// physics to pixel: a uniform film renders the reflectance the film tables predict.
#include "support/fluid_scene.h"
#include "support/gpu_fixture.h"

#include "burst/film_burst.h"
#include "burst/gpu_burst.h"
#include "fluid/gpu_solver.h"
#include "render/bubble_renderer.h"
#include "render/image_output.h"
#include "scene/input_error.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>

#include <cstring>
#include <filesystem>
#include <map>

namespace bubble {
namespace {

using testing::GpuTest;
namespace fs = std::filesystem;

struct Frame {
    int width, height;
    std::vector<float> rgba; // display-referred (PNG) or HDR, linear
};

// The camera that frames the renderer's whole surface.
OrbitCamera framedCamera(const BubbleRenderer& renderer) {
    glm::vec3 centre;
    float radius;
    boundingSphere(renderer.vertices(), centre, radius);
    return frameSphere(centre, radius);
}

// The film in `state` drawn by `renderer` into `target`: the renderer's HDR image.
std::vector<unsigned char> hdrFrame(vk::Context& context, BubbleRenderer& renderer, const vk::Buffer& state, uint32_t n,
                                    const OrbitCamera& camera, const vk::OffscreenTarget& target) {
    context.submitOnce([&](VkCommandBuffer cmd) {
        renderer.record(cmd, state, n, camera, target.color().get(), target.color().view(), {target.width(), target.height()});
    });
    return vk::readbackImage(context, renderer.hdr(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

// burst_seconds > 0: the film poked on its side facing the camera after the steps, drawn that
// long into its burst.
Frame renderScene(vk::Context& context, const char* scene, RenderSettings settings,
                  const std::function<void(OrbitCamera&)>& adjust_camera,
                  const std::function<void(const FluidGrid&, FluidState&)>& edit, bool hdr, double burst_seconds = 0,
                  uint32_t scale = 1) {
    const SubdivisionSurface surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/" + scene);
    FluidParams params;
    params.model = FilmModel::Stam; // the golden images check the drawing, made from Stam's flow
    params.resolution = 16;
    params.seed = 7;
    const FluidGrid grid = buildFluidGrid(surface, params.resolution);
    GpuFluidSolver solver(context, grid, params);
    if (edit) {
        FluidState state = solver.state();
        edit(grid, state);
        solver.setState(state);
    } else {
        for (int i = 0; i < 10; ++i) solver.step({});
    }
    GpuBurstEngine burst_engine(context, grid);
    const vk::Buffer burst_drawn(context, GpuBurstEngine::drawBytes(grid), GpuBurstEngine::kDrawUsage, vk::MemoryUse::GpuOnly);
    FilmBurst burst(grid, params, BurstParams{}, burst_engine);
    if (burst_seconds > 0) {
        burst_engine.setFilm(solver.currentState());
        burst.poke(glm::dvec3(0.4, 0.6, 2), 0.0, [&] { return solver.state().cells; });
        burst.advance(burst_seconds);
        settings.burst = true;
        settings.droplets = uint32_t(grid.cellCount());
    }
    const FilmLuts luts = bakeFilmLuts(Colorimetry("D65"));
    settings.tessellation = 12;
    BubbleRenderer renderer(context, surface.limit, luts, VK_FORMAT_R16G16B16A16_SFLOAT, settings);
    OrbitCamera camera = framedCamera(renderer);
    if (adjust_camera) adjust_camera(camera);
    const uint32_t w = 320 * scale, h = 240 * scale;
    vk::OffscreenTarget target(context, w, h);
    context.submitOnce([&](VkCommandBuffer cmd) {
        if (settings.burst) burst_engine.recordDraw(cmd, burst.clock().push(burst.clock().clock()), burst_drawn);
        renderer.record(cmd, settings.burst ? burst_drawn : solver.currentState(), grid.n, camera, target.color().get(),
                        target.color().view(), {w, h});
        vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    });
    Frame f{int(w), int(h), {}};
    if (hdr) {
        const auto bytes = vk::readbackImage(context, renderer.hdr(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
        const auto* halves = reinterpret_cast<const Imath::half*>(bytes.data());
        f.rgba.resize(size_t(w) * h * 4);
        for (size_t i = 0; i < f.rgba.size(); ++i) f.rgba[i] = float(halves[i]);
    } else {
        f.rgba = target.readbackRgba(context);
    }
    return f;
}

// How far a frame may stray from a golden image made on lavapipe: on lavapipe itself, only as
// far as run-to-run noise goes; on a GPU, also as far as its own rasterisation rules, fused
// multiply-add and fast math take the flow and the shading (the flow's state feeds the colours).
struct GoldenTolerance {
    int threshold;  // a pixel is bad when a channel differs by more than this (8-bit sRGB)
    double max_bad; // the share of pixels that may be bad
};
GoldenTolerance goldenTolerance(const vk::Context& context) {
    return context.properties().deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ? GoldenTolerance{10, 0.005}
                                                                           : GoldenTolerance{24, 0.03};
}

// Compares 8-bit sRGB values with a golden PNG: at most the tolerance's share of pixels may
// have a channel that differs by more than its threshold.
void compareWithGolden(const Frame& frame, const std::string& name, GoldenTolerance tolerance) {
    const int threshold = tolerance.threshold;
    const double max_bad = tolerance.max_bad;
    const fs::path golden = fs::path(BUBBLE_GOLDEN_DIR) / (name + ".png");
    const fs::path artifacts = fs::path(BUBBLE_ARTIFACT_DIR) / "golden";
    fs::create_directories(artifacts);
    const fs::path actual = artifacts / (name + ".actual.png");
    writeImage(actual.string(), frame.width, frame.height, frame.rgba);
    auto in = OIIO::ImageInput::open(golden.string());
    ASSERT_TRUE(in) << "no golden image " << golden << "; look at " << actual
                    << " and run scripts/approve_goldens.sh to accept it";
    const auto& spec = in->spec();
    ASSERT_EQ(spec.width, frame.width);
    ASSERT_EQ(spec.height, frame.height);
    std::vector<uint8_t> expected(size_t(spec.width) * spec.height * 4), got(expected.size());
    in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, expected.data());
    {
        auto again = OIIO::ImageInput::open(actual.string());
        again->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, got.data());
    }
    size_t bad = 0;
    std::vector<float> diff(expected.size());
    for (size_t p = 0; p < expected.size() / 4; ++p) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(int(expected[p * 4 + c]) - int(got[p * 4 + c])));
        bad += worst > threshold;
        for (int c = 0; c < 3; ++c) diff[p * 4 + c] = std::min(1.0f, float(worst) / 32.0f);
        diff[p * 4 + 3] = 1.0f;
    }
    const double share = double(bad) / double(expected.size() / 4);
    if (share > max_bad) writeImage((artifacts / (name + ".diff.png")).string(), frame.width, frame.height, diff);
    EXPECT_LE(share, max_bad) << name << ": " << bad << " pixels differ by more than " << threshold << "; see " << actual;
    if (share <= max_bad) fs::remove(actual);
}

TEST_F(GpuTest, GoldenCube) {
    compareWithGolden(renderScene(context(), "cube.gltf", {}, nullptr, nullptr, false), "cube", goldenTolerance(context()));
}

// A burst, poked on the camera's side, 2 ms in: the hole with its rim and droplets, the
// background untouched inside it.
TEST_F(GpuTest, GoldenBurst) {
    compareWithGolden(renderScene(context(), "cube.gltf", {}, nullptr, nullptr, false, 2e-3), "burst", goldenTolerance(context()));
}

// Anti-aliasing: the cube's silhouette against a 4x4 supersampled reference, box-filtered in
// linear light, over the reference's edges. The opaque thickness view makes the silhouette the
// frame's sharpest edge (the sky's tiles and pillars are filtered in their shader at any count).
TEST_F(GpuTest, AntiAliasedEdgesAreNearerASupersampledReference) {
    RenderSettings anti_aliased, aliased, reference;
    anti_aliased.debug_view = aliased.debug_view = reference.debug_view = 1;
    aliased.samples = reference.samples = 1;
    const Frame big = renderScene(context(), "cube.gltf", reference, nullptr, nullptr, true, 0, 4);
    std::vector<float> filtered(size_t(320) * 240 * 4, 0.0f);
    for (int y = 0; y < 240 * 4; ++y)
        for (int x = 0; x < 320 * 4; ++x)
            for (int c = 0; c < 4; ++c)
                filtered[(size_t(y / 4) * 320 + size_t(x / 4)) * 4 + c] += big.rgba[(size_t(y) * 1280 + size_t(x)) * 4 + c] / 16.0f;
    // Over the reference's edges: pixels whose luminance differs from a neighbour's by a tenth.
    auto luminance = [&](const std::vector<float>& px, int x, int y) {
        const size_t i = (size_t(y) * 320 + size_t(x)) * 4;
        return 0.2126f * std::min(px[i], 4.0f) + 0.7152f * std::min(px[i + 1], 4.0f) + 0.0722f * std::min(px[i + 2], 4.0f);
    };
    auto meanError = [&](const Frame& f) {
        double sum = 0;
        int edges = 0;
        for (int y = 1; y + 1 < 240; ++y)
            for (int x = 1; x + 1 < 320; ++x) {
                const float l = luminance(filtered, x, y);
                const bool edge = std::abs(l - luminance(filtered, x + 1, y)) > 0.1f || std::abs(l - luminance(filtered, x, y + 1)) > 0.1f;
                if (!edge) continue;
                ++edges;
                sum += std::abs(luminance(f.rgba, x, y) - l);
            }
        EXPECT_GT(edges, 200);
        return sum / std::max(edges, 1);
    };
    const double with = meanError(renderScene(context(), "cube.gltf", anti_aliased, nullptr, nullptr, true));
    const double without = meanError(renderScene(context(), "cube.gltf", aliased, nullptr, nullptr, true));
    std::printf("mean error against the reference: %.5f anti-aliased, %.5f without\n", with, without);
    EXPECT_LT(with, 0.7 * without);
}

// The background is drawn into each frame while the camera moves and kept once it holds still
// (bubble_renderer.h): frames that copy the kept one match the frame that drew it, to the bit,
// also after the camera moved away and came back.
TEST_F(GpuTest, KeptBackgroundGivesTheSamePixelsAsDrawingIt) {
    const SubdivisionSurface surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf");
    FluidParams params;
    params.resolution = 16;
    const FluidGrid grid = buildFluidGrid(surface, params.resolution);
    GpuFluidSolver solver(context(), grid, params);
    for (uint32_t samples : {4u, 1u}) { // the kept image copied into the samples, or into the frame itself
        SCOPED_TRACE("samples " + std::to_string(samples));
        RenderSettings settings;
        settings.samples = samples;
        BubbleRenderer renderer(context(), surface.limit, bakeFilmLuts(Colorimetry("D65")), VK_FORMAT_R16G16B16A16_SFLOAT, settings);
        const OrbitCamera still = framedCamera(renderer);
        OrbitCamera moved = still;
        moved.yaw += 0.3f;
        vk::OffscreenTarget target(context(), 160, 120);
        auto frame = [&](const OrbitCamera& camera) { return hdrFrame(context(), renderer, solver.currentState(), grid.n, camera, target); };
        const auto drawn = frame(still);  // drawn into the frame
        const auto kept = frame(still);   // drawn into the kept image, copied
        const auto copied = frame(still); // copied
        const auto other = frame(moved);
        frame(still);
        const auto back = frame(still);
        EXPECT_TRUE(kept == drawn);
        EXPECT_TRUE(copied == drawn);
        EXPECT_TRUE(back == drawn);
        EXPECT_FALSE(other == drawn) << "the moved camera sees another picture";
    }
}

// Multisampled, the samples are drawn and resolved only inside the film's projected bounds, the
// rest of the frame being the single-sample background (bubble_renderer.h): the same pixels, to
// the bit, as drawing every pixel with samples, whether the background is drawn or kept, with
// the film in the middle, partly outside the frame, or around the eye. Without the whole HDR
// image, the output outside the bounds comes from the kept background tone-mapped once and the
// film's part is tone-mapped from the samples themselves, with no resolve: the same output, to
// the bit, whatever was kept, at two exposures; and the whole HDR image's tone-mapped but for
// the rounding of its resolve (half floats).
TEST_F(GpuTest, SamplesInTheFilmsBoundsGiveTheSamePixels) {
    const auto scene = testing::loadFluidScene("bubble.gltf", 16);
    const SubdivisionSurface& surface = scene->surface;
    const FluidGrid& grid = scene->grid;
    FluidParams params;
    params.resolution = grid.n;
    GpuFluidSolver solver(context(), grid, params);
    RenderSettings bounded, whole, display;
    whole.samples_in_film_bounds = false;
    display.whole_hdr = false;
    const FilmLuts luts = bakeFilmLuts(Colorimetry("D65"));
    BubbleRenderer bounded_renderer(context(), surface.limit, luts, VK_FORMAT_R16G16B16A16_SFLOAT, bounded);
    BubbleRenderer whole_renderer(context(), surface.limit, luts, VK_FORMAT_R16G16B16A16_SFLOAT, whole);
    BubbleRenderer display_renderer(context(), surface.limit, luts, VK_FORMAT_R16G16B16A16_SFLOAT, display);
    glm::vec3 centre;
    float radius;
    boundingSphere(bounded_renderer.vertices(), centre, radius);
    const OrbitCamera framed = frameSphere(centre, radius);
    OrbitCamera aside = framed; // the film partly beyond the frame's right edge
    aside.target -= 0.8f * radius * glm::normalize(glm::vec3(glm::inverse(framed.view())[0]));
    OrbitCamera inside = framed; // the eye within the film
    inside.distance = 0.2f * radius;
    vk::OffscreenTarget target(context(), 160, 120);
    struct Frame {
        std::vector<unsigned char> hdr, output;
    };
    auto frame = [&](BubbleRenderer& renderer, const OrbitCamera& camera) {
        context().submitOnce([&](VkCommandBuffer cmd) {
            // Magenta where the frame would leave the output as it was.
            vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
            const VkClearColorValue magenta{{1.0f, 0.0f, 1.0f, 1.0f}};
            const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            vkCmdClearColorImage(cmd, target.color().get(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &magenta, 1, &range);
            renderer.record(cmd, solver.currentState(), grid.n, camera, target.color().get(), target.color().view(), {160, 120});
            vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        });
        return Frame{vk::readbackImage(context(), renderer.hdr(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL),
                     vk::readbackImage(context(), target.color(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL)};
    };
    // The largest difference between two outputs' display values (half floats).
    auto largestDifference = [](const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
        const auto* x = reinterpret_cast<const Imath::half*>(a.data());
        const auto* y = reinterpret_cast<const Imath::half*>(b.data());
        float largest = 0.0f;
        for (size_t i = 0; i < a.size() / sizeof(Imath::half); ++i) largest = std::max(largest, std::abs(float(x[i]) - float(y[i])));
        return largest;
    };
    std::map<std::pair<std::string, float>, std::vector<unsigned char>> display_drawn; // by camera and exposure
    for (const auto& [name, camera] : {std::pair{"framed", framed}, std::pair{"aside", aside}, std::pair{"inside", inside}})
        for (const char* background : {"drawn", "kept", "copied", "copied, exposed anew"}) {
            SCOPED_TRACE(std::string(name) + ", background " + background);
            const float exposure = background[std::strlen(background) - 1] == 'w' ? 2.0f : 1.0f;
            for (BubbleRenderer* r : {&bounded_renderer, &whole_renderer, &display_renderer}) r->settings().exposure = exposure;
            const Frame reference = frame(whole_renderer, camera), bounded_frame = frame(bounded_renderer, camera);
            EXPECT_TRUE(bounded_frame.hdr == reference.hdr);
            EXPECT_TRUE(bounded_frame.output == reference.output);
            const Frame display = frame(display_renderer, camera);
            const auto [first, added] = display_drawn.try_emplace({name, exposure}, display.output);
            EXPECT_TRUE(display.output == first->second) << "the display frame depends on what was kept";
            EXPECT_LT(largestDifference(display.output, reference.output), 4e-3f);
        }
    // The surface evaluated anew (as after the cage moves) resets the renderer's descriptor pool:
    // its next frames, and the kept display, are made from sets allocated afresh.
    display_renderer.updateSurface(surface.limit);
    display_renderer.settings().exposure = 1.0f;
    for (const char* background : {"drawn", "kept", "copied"}) {
        SCOPED_TRACE(std::string("after the surface's update, background ") + background);
        EXPECT_TRUE(frame(display_renderer, framed).output == display_drawn.at({"framed", 1.0f}));
    }
}

// The film's levels of detail and patch culling (render/detail_levels.h) on the 54-patch bubble:
// culling leaves the picture as it was, pixel for pixel; a far view draws a coarser level that
// changes it, but by little.
TEST_F(GpuTest, PatchCullingKeepsThePictureAndFarViewsDrawCoarserLevels) {
    auto meanDifference = [](const Frame& a, const Frame& b) {
        double sum = 0;
        for (size_t i = 0; i < a.rgba.size(); ++i) sum += std::abs(a.rgba[i] - b.rgba[i]);
        return sum / double(a.rgba.size());
    };
    RenderSettings finest, culled;
    finest.detail_error_px = culled.detail_error_px = 0.0f;
    finest.cull_patches = false;
    EXPECT_EQ(meanDifference(renderScene(context(), "bubble.gltf", finest, nullptr, nullptr, false),
                             renderScene(context(), "bubble.gltf", culled, nullptr, nullptr, false)),
              0.0);
    auto far = [](OrbitCamera& c) { c.distance *= 3.0f; };
    const RenderSettings adaptive; // the defaults
    const double difference = meanDifference(renderScene(context(), "bubble.gltf", finest, far, nullptr, false),
                                             renderScene(context(), "bubble.gltf", adaptive, far, nullptr, false));
    std::printf("far view: mean difference %.5f from the finest level\n", difference);
    EXPECT_GT(difference, 0.0) << "a coarser level was drawn";
    EXPECT_LT(difference, 0.002);
}

// The sun's highlight drawn in passes of its own over the triangles it can reach gives the
// picture the film's passes give with it, on both sides of the film (HDR, up to the half-float
// rounding of adding it in a pass of its own).
TEST_F(GpuTest, HighlightInPassesOfItsOwnGivesTheSamePicture) {
    RenderSettings together, apart, unlit;
    together.highlight_apart = false;
    unlit.sun_radiance = 0.0f;
    for (RenderSettings* s : {&together, &apart, &unlit}) {
        s->sun_direction = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f));
        s->detail_error_px = 0.0f; // the finest triangles: the highlight reaches a few of them
    }
    const Frame a = renderScene(context(), "bubble.gltf", together, nullptr, nullptr, true);
    const Frame b = renderScene(context(), "bubble.gltf", apart, nullptr, nullptr, true);
    const Frame dark = renderScene(context(), "bubble.gltf", unlit, nullptr, nullptr, true);
    double worst = 0;
    size_t lit_pixels = 0, lit_left = 0, lit_right = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i) {
        worst = std::max(worst, std::abs(double(a.rgba[i]) - b.rgba[i]) / std::max(1.0, std::abs(double(a.rgba[i]))));
        if (i % 4 == 3 || !(a.rgba[i] - dark.rgba[i] > 0.05f)) continue;
        ++lit_pixels;
        ((i / 4) % size_t(a.width) < size_t(a.width) / 2 ? lit_left : lit_right) += 1;
    }
    std::printf("highlight: %zu lit channel values (%zu left, %zu right), worst relative difference %.2g\n", lit_pixels, lit_left,
                lit_right, worst);
    EXPECT_GT(lit_left, 0u) << "the far side's highlight is in view";
    EXPECT_GT(lit_right, 0u) << "the near side's highlight is in view";
    EXPECT_LT(worst, 2e-3);
}

// The GPU profile's renderer (vk/device_profile.h: the samples over the whole frame, the
// highlight in the film's passes) and its flow give the CPU driver's picture, within the
// half-float rounding of the highlight's own passes.
TEST_F(GpuTest, EveryDeviceProfileGivesTheSamePicture) {
    RenderSettings settings;
    settings.sun_direction = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f));
    settings.detail_error_px = 0.0f;
    useProfile("cpu");
    const Frame a = renderScene(context(), "bubble.gltf", settings, nullptr, nullptr, true);
    useProfile("discrete");
    const Frame b = renderScene(context(), "bubble.gltf", settings, nullptr, nullptr, true);
    double worst = 0;
    for (size_t i = 0; i < a.rgba.size(); ++i)
        worst = std::max(worst, std::abs(double(a.rgba[i]) - b.rgba[i]) / std::max(1.0, std::abs(double(a.rgba[i]))));
    std::printf("cpu and discrete profiles: worst relative difference %.2g\n", worst);
    EXPECT_LT(worst, 2e-3);
}

// The renderer keeps the lit triangles while the eye, the sun and the level hold still: after
// the camera turns, or the sun moves, its frame is a fresh renderer's to the bit.
TEST_F(GpuTest, HighlightFollowsTheCameraAndTheSun) {
    const auto scene = testing::loadFluidScene("bubble.gltf", 16);
    FluidParams params;
    params.resolution = scene->grid.n;
    GpuFluidSolver solver(context(), scene->grid, params);
    RenderSettings settings;
    settings.detail_error_px = 0.0f; // the finest triangles: the highlight is drawn apart
    const FilmLuts luts = bakeFilmLuts(Colorimetry("D65"));
    BubbleRenderer kept(context(), scene->surface.limit, luts, VK_FORMAT_R16G16B16A16_SFLOAT, settings);
    const OrbitCamera first = framedCamera(kept);
    OrbitCamera turned = first;
    turned.yaw += 0.6f;
    vk::OffscreenTarget target(context(), 160, 120);
    auto frame = [&](BubbleRenderer& renderer, const OrbitCamera& camera) {
        return hdrFrame(context(), renderer, solver.currentState(), scene->grid.n, camera, target);
    };
    const auto before = frame(kept, first);
    EXPECT_TRUE(frame(kept, first) == before) << "a still view draws the same frame";
    const glm::vec3 moved_sun = glm::normalize(glm::vec3(-0.5f, 0.6f, 0.6f));
    for (const auto& [what, camera, sun] : {std::tuple{"the camera turned", turned, settings.sun_direction},
                                            std::tuple{"the sun moved", turned, moved_sun}}) {
        SCOPED_TRACE(what);
        kept.settings().sun_direction = sun;
        RenderSettings fresh_settings = settings;
        fresh_settings.sun_direction = sun;
        BubbleRenderer fresh(context(), scene->surface.limit, luts, VK_FORMAT_R16G16B16A16_SFLOAT, fresh_settings);
        frame(fresh, camera); // its background kept, as the other's is after one frame
        const auto kept_frame = frame(kept, camera);
        frame(kept, camera);
        EXPECT_TRUE(frame(kept, camera) == frame(fresh, camera));
        EXPECT_FALSE(kept_frame == before);
    }
}

TEST_F(GpuTest, GoldenRingFilm) {
    // An open film is mostly see-through: the thickness view shows its geometry and flow.
    RenderSettings thickness_view;
    thickness_view.debug_view = 1;
    auto facing = [](OrbitCamera& c) { c.yaw = 1.25f; }; // nearer the film's normal (+z)
    compareWithGolden(renderScene(context(), "ring_film.gltf", thickness_view, facing, nullptr, false), "ring_film", goldenTolerance(context()));
}

TEST_F(GpuTest, UniformFilmRendersTheReflectanceTheTablesPredict) {
    const FilmLuts luts = bakeFilmLuts(Colorimetry("D65"));
    for (float thickness : {150.0f, 400.0f, 700.0f}) {
        RenderSettings settings;
        settings.debug_view = 4; // 4 k_r per channel, opaque
        // Looking straight at the cube's +z face: the image centre sees the film at normal incidence.
        auto head_on = [](OrbitCamera& c) {
            c.yaw = float(M_PI / 2);
            c.pitch = 0;
        };
        const Frame f = renderScene(context(), "cube.gltf", settings, head_on,
                                    [&](const FluidGrid&, FluidState& s) {
                                        for (auto& c : s.cells) c = glm::vec4(0, 0, thickness, 0);
                                    },
                                    true);
        const size_t centre = (size_t(f.height / 2) * f.width + f.width / 2) * 4;
        const Rgb expected = luts.lookup(FilmTable::Environment, thickness, 1.0);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(f.rgba[centre + c], 4.0 * expected[c], 4.0 * 2e-3) << thickness << " nm, channel " << c;
    }
}

// An opaque equirectangular image in the test artefacts, pixel (x, y) of colour(x, y).
fs::path writeEnvironmentImage(const char* name, int w, int h, const std::function<glm::vec3(int, int)>& colour) {
    const fs::path image = fs::path(BUBBLE_ARTIFACT_DIR) / name;
    fs::create_directories(image.parent_path());
    std::vector<float> rgba(size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const glm::vec3 c = colour(x, y);
            float* p = &rgba[(size_t(y) * w + x) * 4];
            p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 1.0f;
        }
    writeImage(image.string(), w, h, rgba);
    return image;
}

TEST_F(GpuTest, EquirectangularEnvironmentIsTheBackground) {
    // Upper hemisphere red, lower blue: the sky above the horizon must come out red.
    const fs::path image = writeEnvironmentImage("env_test.exr", 64, 32, [](int, int y) {
        return y < 16 ? glm::vec3(0.8f, 0.0f, 0.0f) : glm::vec3(0.0f, 0.0f, 0.8f);
    });
    const SubdivisionSurface surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf");
    const FluidGrid grid = buildFluidGrid(surface, 16);
    GpuFluidSolver solver(context(), grid, FluidParams{});
    BubbleRenderer renderer(context(), surface.limit, bakeFilmLuts(Colorimetry("D65")), VK_FORMAT_R16G16B16A16_SFLOAT, {},
                            image.string());
    OrbitCamera camera = frameSphere(glm::vec3(0), 1.0f);
    camera.pitch = 0;
    vk::OffscreenTarget target(context(), 64, 64);
    context().submitOnce([&](VkCommandBuffer cmd) {
        renderer.record(cmd, solver.currentState(), grid.n, camera, target.color().get(), target.color().view(), {64, 64});
        vk::transition(cmd, target.color(), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    });
    const auto px = target.readbackRgba(context());
    const float* top = &px[(2 * 64 + 2) * 4];
    const float* bottom = &px[(61 * 64 + 2) * 4];
    EXPECT_GT(top[0], 0.3f);
    EXPECT_LT(top[2], 0.05f);
    EXPECT_GT(bottom[2], 0.3f);
    EXPECT_LT(bottom[0], 0.05f);
    EXPECT_THROW(BubbleRenderer(context(), surface.limit, bakeFilmLuts(Colorimetry("D65")), VK_FORMAT_R16G16B16A16_SFLOAT, {},
                                "/no/such/sky.hdr"),
                 InputError);
}

} // namespace
} // namespace bubble

namespace bubble {
namespace {

// --sun-from-environment: a warm spot in a dim sky becomes the sun, its direction from where it
// lies in the image (and the environment's turn), its tint from its colour.
TEST_F(GpuTest, SunComesFromTheEnvironmentsBrightestRegion) {
    const fs::path image = writeEnvironmentImage("sun_test.exr", 128, 64, [](int x, int y) {
        // The spot at u = 0.75, v = 0.25: longitude +90 degrees (+z), 45 degrees above the horizon.
        const bool spot = std::abs(x - 96) <= 2 && std::abs(y - 16) <= 2;
        return spot ? glm::vec3(200.0f, 150.0f, 80.0f) : glm::vec3(0.3f, 0.4f, 0.6f);
    });
    const SubdivisionSurface surface = loadSubdivisionSurface(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf");
    RenderSettings settings;
    settings.sun_from_environment = true;
    BubbleRenderer renderer(context(), surface.limit, bakeFilmLuts(Colorimetry("D65")), VK_FORMAT_R16G16B16A16_SFLOAT, settings,
                            image.string());
    const glm::vec3 d = renderer.settings().sun_direction;
    EXPECT_NEAR(d.x, 0.0f, 0.05f);
    EXPECT_NEAR(d.y, std::sqrt(0.5f), 0.05f);
    EXPECT_NEAR(d.z, std::sqrt(0.5f), 0.05f);
    const glm::vec3 c = renderer.settings().sun_colour;
    EXPECT_NEAR(glm::dot(c, glm::vec3(0.2126f, 0.7152f, 0.0722f)), 1.0f, 1e-4f);
    EXPECT_GT(c.r, c.b * 2.0f) << "its warm colour";
    // Turned by 90 degrees about +y, the sun turns with it: from +z to +x.
    settings.environment_rotation = float(M_PI / 2);
    BubbleRenderer turned(context(), surface.limit, bakeFilmLuts(Colorimetry("D65")), VK_FORMAT_R16G16B16A16_SFLOAT, settings,
                          image.string());
    EXPECT_NEAR(turned.settings().sun_direction.x, std::sqrt(0.5f), 0.05f);
    EXPECT_NEAR(turned.settings().sun_direction.z, 0.0f, 0.05f);
}

} // namespace
} // namespace bubble
