// The scene-settings reader: camera, sun, film and bubble's extras from a glTF, and a clear
// error for every bad value. Each case edits scenes/cube.gltf's JSON and reads it from memory.
#include "scene/input_error.h"
#include "scene/scene_settings.h"
#include "support/gltf_edit.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

namespace bubble {
namespace {

using nlohmann::json;

using test::addFloats;

json cube() { return test::sceneJson("cube.gltf"); }

SceneSettings read(const json& doc) {
    const std::string text = doc.dump();
    return sceneFileFromMemory("scene.gltf", reinterpret_cast<const unsigned char*>(text.data()), text.size(),
                               BUBBLE_SCENES_DIR)
        .settings;
}

std::string errorOf(const json& doc) {
    try {
        read(doc);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

json withNode(json doc, const json& node) {
    doc["nodes"].push_back(node);
    doc["scenes"][0]["nodes"].push_back(doc["nodes"].size() - 1);
    return doc;
}

TEST(SceneSettings, CameraFromTheFirstPerspectiveCameraNode) {
    json doc = cube();
    doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}});
    // Turned 90 degrees about +y: the camera's -z looks along -x.
    doc = withNode(doc, {{"camera", 0}, {"translation", {4, 1, 0}}, {"rotation", {0, std::sqrt(0.5), 0, std::sqrt(0.5)}}});
    const SceneSettings s = read(doc);
    ASSERT_TRUE(s.camera.has_value());
    EXPECT_NEAR(s.camera->position.x, 4, 1e-6);
    EXPECT_NEAR(s.camera->position.y, 1, 1e-6);
    EXPECT_NEAR(s.camera->forward.x, -1, 1e-6);
    EXPECT_NEAR(s.camera->forward.z, 0, 1e-6);
    EXPECT_NEAR(s.camera->yfov, 0.7, 1e-6);
}

TEST(SceneSettings, SunFromTheFirstDirectionalLight) {
    json doc = cube();
    doc["extensionsUsed"] = {"KHR_lights_punctual"};
    doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "directional"}, {"intensity", 2.5}}});
    // Pointing straight down (-z turned onto -y): the direction towards the light is +y.
    doc = withNode(doc, {{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}},
                         {"rotation", {-std::sqrt(0.5), 0, 0, std::sqrt(0.5)}}});
    const SceneSettings s = read(doc);
    ASSERT_TRUE(s.sun_direction.has_value());
    EXPECT_NEAR(s.sun_direction->y, 1, 1e-6);
    EXPECT_NEAR(s.sun_intensity, 2.5, 1e-6);
}

TEST(SceneSettings, FilmFromIridescence) {
    json doc = cube();
    doc["materials"] = json::array({{{"extensions", {{"KHR_materials_iridescence",
                                                       {{"iridescenceIor", 1.4},
                                                        {"iridescenceThicknessMinimum", 150},
                                                        {"iridescenceThicknessMaximum", 650}}}}}}});
    const SceneSettings s = read(doc);
    EXPECT_DOUBLE_EQ(s.film_ior, 1.4);
    EXPECT_DOUBLE_EQ(s.fluid.thickness_min_nm, 150);
    EXPECT_DOUBLE_EQ(s.fluid.thickness_max_nm, 650);
}

TEST(SceneSettings, ExtrasSetTheFlowAndWarnOfUnknownKeys) {
    json doc = cube();
    doc["scenes"][0]["extras"]["bubble"] = {{"resolution", 48}, {"viscosity", 0.001}, {"gravity", 2},
                                            {"drainage", 0.05}, {"evaporation", 3}, {"dt", 0.01},
                                            {"seed", 7},        {"exposure", 1.5},   {"maccormack", true},
                                            {"thickness_min_nm", 100}, {"thickness_max_nm", 300}, {"sparkle", 1},
                                            {"model", "stam"}, {"surfactant", 2e-7}, {"air_flow", 0.1},
                                            {"metres_per_unit", 0.02}, {"rupture_nm", 20}, {"uniform_surfactant", true}};
    const SceneSettings s = read(doc);
    EXPECT_EQ(s.fluid.resolution, 48u);
    EXPECT_TRUE(s.has_resolution);
    EXPECT_DOUBLE_EQ(s.fluid.viscosity, 0.001);
    EXPECT_DOUBLE_EQ(s.fluid.gravity, 2);
    EXPECT_DOUBLE_EQ(s.fluid.drainage, 0.05);
    EXPECT_DOUBLE_EQ(s.fluid.evaporation, 3);
    EXPECT_DOUBLE_EQ(s.fluid.dt, 0.01);
    EXPECT_EQ(s.fluid.seed, 7u);
    EXPECT_FLOAT_EQ(s.exposure, 1.5f);
    EXPECT_TRUE(s.fluid.maccormack);
    EXPECT_DOUBLE_EQ(s.fluid.thickness_max_nm, 300);
    EXPECT_EQ(s.fluid.model, FilmModel::Stam);
    EXPECT_DOUBLE_EQ(s.fluid.surfactant, 2e-7);
    EXPECT_DOUBLE_EQ(s.fluid.air_flow, 0.1);
    EXPECT_DOUBLE_EQ(s.fluid.metres_per_unit, 0.02);
    EXPECT_DOUBLE_EQ(s.fluid.rupture_nm, 20);
    EXPECT_TRUE(s.fluid.uniform_surfactant);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("scene.extras.bubble.sparkle is not a bubble setting"), std::string::npos);
}

TEST(SceneSettings, EveryBadExtrasValueIsAnErrorNamingItsKey) {
    const std::vector<std::tuple<const char*, json, const char*>> cases = {
        {"resolution", 17, "17 is not even"},
        {"resolution", 1024, "1024 is outside [16, 512]"},
        {"resolution", "64", "must be a number"},
        {"viscosity", -1, "-1 is outside [0, 0.01]"},
        {"viscosity", 1e300, "is outside [0, 0.01]"},
        {"model", "navier", "must be \"chemomechanical\" or \"stam\""},
        {"surfactant", 0, "0 is outside [1e-09, 0.0001]"},
        {"air_flow", 5, "5 is outside [0, 2] m/s"},
        {"gravity", 1000, "is outside [0, 100]"},
        {"drainage", -0.1, "is outside [0, 10]"},
        {"evaporation", 1e5, "is outside [0, 10000]"},
        {"dt", 0, "0 is outside [1e-05, 0.1]"},
        {"dt", nullptr, "is null"},
        {"seed", 1.5, "1.5 is not a whole number"},
        {"seed", -3, "is outside"},
        {"exposure", 0, "0 is outside [0.001, 1000]"},
        {"maccormack", 1, "must be true or false"},
        {"environment", 3, "must be an image file name"},
        {"thickness_min_nm", -5, "-5 is outside [0, 100000]"},
        {"thickness_max_nm", "thick", "must be a number"},
    };
    for (const auto& [key, value, message] : cases) {
        json doc = cube();
        doc["scenes"][0]["extras"]["bubble"] = {{key, value}};
        const std::string error = errorOf(doc);
        EXPECT_NE(error.find(std::string("scene.gltf: scene.extras.bubble.") + key), std::string::npos) << error;
        EXPECT_NE(error.find(message), std::string::npos) << key << ": " << error;
    }
    json swapped = cube();
    swapped["scenes"][0]["extras"]["bubble"] = {{"thickness_min_nm", 500}, {"thickness_max_nm", 100}};
    EXPECT_NE(errorOf(swapped).find("thickness_min_nm 500.000000 is above thickness_max_nm 100.000000"), std::string::npos);
    json not_object = cube();
    not_object["scenes"][0]["extras"]["bubble"] = 3;
    EXPECT_NE(errorOf(not_object).find("scene.extras.bubble: must be an object"), std::string::npos) << errorOf(not_object);
}

TEST(SceneSettings, BadCameraAndLightAreErrors) {
    json doc = cube();
    doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 3.2}, {"znear", 0.1}}}}});
    const std::string wide = errorOf(withNode(doc, {{"camera", 0}}));
    EXPECT_NE(wide.find("cameras[0].perspective.yfov: 3.2 rad: 183.346"), std::string::npos) << wide;
    EXPECT_NE(wide.find("is outside [1, 170] degrees"), std::string::npos) << wide;
    doc["cameras"][0]["perspective"]["yfov"] = 0.8;
    EXPECT_NE(errorOf(withNode(doc, {{"camera", 0}, {"scale", {0, 0, 0}}})).find("has no view direction"), std::string::npos);
    json lit = cube();
    lit["extensionsUsed"] = {"KHR_lights_punctual"};
    lit["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "directional"}, {"intensity", -1}}});
    EXPECT_NE(errorOf(withNode(lit, {{"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}})).find("lights[0]: intensity"),
              std::string::npos);
    EXPECT_NE(errorOf(withNode(lit, {{"extensions", {{"KHR_lights_punctual", {{"light", 4}}}}}})).find("light 4 does not exist"),
              std::string::npos);
}

} // namespace
} // namespace bubble

namespace bubble {
namespace {

// The cube with a camera node (cameraNode()) at (0, 0, 5) looking along -z.
json withCamera() {
    json doc = cube();
    doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 0.7}, {"znear", 0.1}}}}});
    return withNode(doc, {{"camera", 0}, {"translation", {0, 0, 5}}});
}

// The camera node withCamera adds, after the cube's.
int cameraNode() { return int(cube()["nodes"].size()); }

json animate(json doc, int node, const char* path, const char* interpolation, const std::vector<float>& times,
             const std::vector<float>& values) {
    const int input = addFloats(doc, times, "SCALAR");
    const int output = addFloats(doc, values, std::string(path) == "rotation" ? "VEC4" : "VEC3");
    doc["animations"].push_back({{"samplers", {{{"input", input}, {"output", output}, {"interpolation", interpolation}}}},
                                 {"channels", {{{"sampler", 0}, {"target", {{"node", node}, {"path", path}}}}}}});
    return doc;
}

TEST(SceneSettings, CameraFollowsItsNodesAnimation) {
    const int node = cameraNode();
    json doc = animate(withCamera(), node, "translation", "LINEAR", {1, 3}, {0, 0, 5, 4, 0, 5});
    const float r = std::sqrt(0.5f);
    doc = animate(doc, node, "rotation", "LINEAR", {0, 2}, {0, 0, 0, 1, 0, r, 0, r}); // 90 degrees about +y
    const SceneSettings s = read(doc);
    ASSERT_TRUE(s.camera && s.camera->animated());
    EXPECT_DOUBLE_EQ(s.camera->duration(), 3.0);
    EXPECT_NEAR(s.camera->at(0).position.x, 0, 1e-6) << "held before the first key";
    EXPECT_NEAR(s.camera->at(2).position.x, 2, 1e-6);
    EXPECT_NEAR(s.camera->at(9).position.x, 4, 1e-6) << "held after the last key";
    // Rotation by slerp: 45 degrees at t = 1, the view axis -z turned towards -x.
    EXPECT_NEAR(s.camera->at(1).forward.x, -std::sqrt(0.5), 1e-5);
    EXPECT_NEAR(s.camera->at(1).forward.z, -std::sqrt(0.5), 1e-5);
    EXPECT_NEAR(s.camera->at(2).forward.x, -1, 1e-5);
}

TEST(SceneSettings, CameraAnimationStepAndCubicSpline) {
    json step = animate(withCamera(), cameraNode(), "translation", "STEP", {0, 1}, {0, 0, 5, 2, 0, 5});
    EXPECT_NEAR(read(step).camera->at(0.9).position.x, 0, 1e-6);
    EXPECT_NEAR(read(step).camera->at(1.0).position.x, 2, 1e-6);
    // Zero tangents: the Hermite spline is smoothstep between the keys.
    json cubic = animate(withCamera(), cameraNode(), "translation", "CUBICSPLINE", {0, 2},
                         {0, 0, 0, 0, 0, 5, 0, 0, 0, /* key 1: */ 0, 0, 0, 4, 0, 5, 0, 0, 0});
    const SceneSettings s = read(cubic);
    EXPECT_NEAR(s.camera->at(1.0).position.x, 2, 1e-6);
    EXPECT_NEAR(s.camera->at(0.5).position.x, 4 * (3 * 0.0625 - 2 * 0.015625), 1e-6);
}

TEST(SceneSettings, BadCameraAnimationsAreErrorsNamingThem) {
    const int node = cameraNode();
    json doc = animate(withCamera(), cameraNode(), "translation", "LINEAR", {0, 1}, {0, 0, 5});
    EXPECT_NE(errorOf(doc).find("animations[0].samplers[0].output: 3 numbers for 2 keyframes (6: 1 value of 3 a keyframe)"), std::string::npos) << errorOf(doc);
    doc = animate(withCamera(), cameraNode(), "translation", "BOUNCY", {0, 1}, {0, 0, 5, 1, 0, 5});
    EXPECT_NE(errorOf(doc).find("interpolation 'BOUNCY'"), std::string::npos) << errorOf(doc);
    doc = animate(withCamera(), cameraNode(), "translation", "LINEAR", {1, 0}, {0, 0, 5, 1, 0, 5});
    EXPECT_NE(errorOf(doc).find("keyframe times must increase"), std::string::npos) << errorOf(doc);
    doc = withCamera();
    doc["nodes"][size_t(node)].erase("translation");
    doc["nodes"][size_t(node)]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1};
    doc = animate(doc, node, "translation", "LINEAR", {0, 1}, {0, 0, 5, 1, 0, 5});
    EXPECT_NE(errorOf(doc).find("given by a matrix"), std::string::npos) << errorOf(doc);
}

} // namespace
} // namespace bubble

namespace bubble {
namespace {

// The viewer's "save settings": a copy of the scene whose extras.bubble reads back as the
// settings it was given, for .gltf and .glb alike (the geometry unchanged).
TEST(SceneSettings, SavedSettingsReadBack) {
    for (const char* name : {"cube.gltf", "cube.glb"}) {
        const std::string scene = std::string(BUBBLE_SCENES_DIR) + "/" + name;
        SavedSettings saved;
        saved.fluid = loadSceneFile(scene).settings.fluid;
        saved.fluid.model = FilmModel::Stam;
        saved.fluid.resolution = 48;
        saved.fluid.surfactant = 3e-6;
        saved.fluid.air_flow = 0.05;
        saved.fluid.viscosity = 2e-4;
        saved.fluid.air_friction = -1; // the model's default: left out
        saved.fluid.seed = 42;
        saved.fluid.uniform_surfactant = true;
        saved.burst.slowdown = 100;
        saved.burst.droplets = false;
        saved.exposure = 1.5f;
        const std::string out = std::string(BUBBLE_ARTIFACT_DIR) + "/saved_" + name;
        std::filesystem::create_directories(BUBBLE_ARTIFACT_DIR);
        saveSceneWithSettings(scene, out, saved);
        const SceneFile back = loadSceneFile(out);
        const FluidParams& f = back.settings.fluid;
        EXPECT_EQ(f.model, FilmModel::Stam) << name;
        EXPECT_EQ(f.resolution, 48u);
        EXPECT_TRUE(back.settings.has_resolution);
        EXPECT_DOUBLE_EQ(f.surfactant, 3e-6);
        EXPECT_DOUBLE_EQ(f.air_flow, 0.05);
        EXPECT_DOUBLE_EQ(f.viscosity, 2e-4);
        EXPECT_DOUBLE_EQ(f.air_friction, -1);
        EXPECT_EQ(f.seed, 42u);
        EXPECT_TRUE(f.uniform_surfactant);
        EXPECT_DOUBLE_EQ(back.settings.burst.slowdown, 100);
        EXPECT_FALSE(back.settings.burst.droplets);
        EXPECT_FLOAT_EQ(back.settings.exposure, 1.5f);
        EXPECT_TRUE(back.settings.warnings.empty()) << back.settings.warnings.front();
        EXPECT_EQ(back.soup.faces.size(), loadSceneFile(scene).soup.faces.size()) << "the geometry stays";
    }
    EXPECT_EQ(savedScenePath("/a/b/bubble.gltf"), "/a/b/bubble.saved.gltf");
}

} // namespace
} // namespace bubble
