// The scene-settings reader: camera, sun, film and bubble's extras from a glTF, and a clear
// error for every bad value. Each case edits scenes/cube.gltf's JSON and reads it from memory.
#include "scene/input_error.h"
#include "scene/scene_settings.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <functional>

namespace bubble {
namespace {

using nlohmann::json;

json cube() {
    std::ifstream in(std::string(BUBBLE_SCENES_DIR) + "/cube.gltf");
    return json::parse(in);
}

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
    EXPECT_NE(errorOf(withNode(doc, {{"camera", 0}})).find("cameras[0]: yfov must be in (0, 3.1) radians"), std::string::npos);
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
