// Animated base meshes: node animations, morph targets and skins give the soup's positions at
// any time, and the limit surface over the moved cage is the moved mesh's limit surface. Each
// case edits a scene's JSON and reads it from memory.
#include "scene/input_error.h"
#include "scene/mesh_rig.h"
#include "scene/scene_settings.h"
#include "subdiv/subdivision_surface.h"
#include "support/gltf_edit.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace bubble {
namespace {

using nlohmann::json;
using test::addFloats;

PolygonSoup soupOf(const json& doc) {
    const std::string text = doc.dump();
    return sceneFileFromMemory("rig.gltf", reinterpret_cast<const unsigned char*>(text.data()), text.size(), BUBBLE_SCENES_DIR).soup;
}

std::string errorOf(const json& doc) {
    try {
        soupOf(doc);
    } catch (const InputError& e) {
        return e.what();
    }
    return "no error";
}

// A sampler and a channel as a new animation; the document's animation count - 1 is its index.
json animate(json doc, int node, const char* path, const char* interpolation, const std::vector<float>& times,
             const std::vector<float>& values, const char* type) {
    const int input = addFloats(doc, times, "SCALAR");
    const int output = addFloats(doc, values, type);
    doc["animations"].push_back({{"name", std::string(path) + " " + interpolation},
                                 {"samplers", {{{"input", input}, {"output", output}, {"interpolation", interpolation}}}},
                                 {"channels", {{{"sampler", 0}, {"target", {{"node", node}, {"path", path}}}}}}});
    return doc;
}

// The cube's 24 positions (from its buffer, as the file holds them).
std::vector<glm::dvec3> cubePositions() {
    PolygonSoup soup = soupOf(test::sceneJson("cube.gltf"));
    return soup.positions;
}

// Targets on the first primitive of mesh 0: each target's displacement of vertex v is
// `displace(t, p_v)`.
json withTargets(json doc, size_t count, const std::vector<glm::dvec3>& positions,
                 const std::function<glm::dvec3(size_t, glm::dvec3)>& displace) {
    for (size_t t = 0; t < count; ++t) {
        std::vector<float> d;
        for (const glm::dvec3& p : positions) {
            const glm::dvec3 x = displace(t, p);
            d.insert(d.end(), {float(x.x), float(x.y), float(x.z)});
        }
        doc["meshes"][0]["primitives"][0]["targets"].push_back({{"POSITION", addFloats(doc, d, "VEC3")}});
    }
    return doc;
}

TEST(MeshRig, AStillMeshHasNoRig) {
    EXPECT_EQ(soupOf(test::sceneJson("cube.gltf")).rig, nullptr);
}

TEST(MeshRig, NodeTranslationRotationAndScaleMoveTheMesh) {
    const auto rest = cubePositions();
    json doc = animate(test::sceneJson("cube.gltf"), 0, "translation", "LINEAR", {0, 2}, {0, 0, 0, 4, 0, 0}, "VEC3");
    const PolygonSoup soup = soupOf(doc);
    ASSERT_TRUE(soup.rig);
    ASSERT_EQ(soup.rig->animations().size(), 1u);
    EXPECT_DOUBLE_EQ(soup.rig->animations()[0].duration, 2.0);
    const auto at = soup.rig->positionsAt(0, 0.5);
    for (size_t v = 0; v < rest.size(); ++v) EXPECT_NEAR(at[v].x, rest[v].x + 1.0, 1e-9);
    // Played in a loop: 2.5 s is 0.5 s.
    EXPECT_NEAR(soup.rig->positionsAt(0, 2.5)[0].x, at[0].x, 1e-9);
    // The rest pose is the file's.
    EXPECT_NEAR(soup.rig->positionsAt(std::nullopt, 0.5)[0].x, rest[0].x, 1e-12);

    const float r = std::sqrt(0.5f);
    json turned = animate(test::sceneJson("cube.gltf"), 0, "rotation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, r, 0, r}, "VEC4");
    const auto half = soupOf(turned).rig->positionsAt(0, 0.5); // 45 degrees about +y by slerp
    const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
    for (size_t v = 0; v < rest.size(); ++v) {
        EXPECT_NEAR(half[v].x, c * rest[v].x + s * rest[v].z, 1e-6);
        EXPECT_NEAR(half[v].z, -s * rest[v].x + c * rest[v].z, 1e-6);
    }
    json scaled = animate(test::sceneJson("cube.gltf"), 0, "scale", "STEP", {0, 1}, {1, 1, 1, 1, 3, 1}, "VEC3");
    EXPECT_NEAR(soupOf(scaled).rig->positionsAt(0, 0.99)[0].y, rest[0].y, 1e-12) << "STEP holds the key";
    EXPECT_NEAR(soupOf(scaled).rig->positionsAt(0, 1.0 - 1e-9)[0].y, rest[0].y, 1e-12);
}

TEST(MeshRig, AParentsAnimationMovesItsChildMesh) {
    json doc = test::sceneJson("cube.gltf");
    doc["nodes"].push_back({{"children", {0}}});
    doc["scenes"][0]["nodes"] = {1};
    doc = animate(doc, 1, "translation", "LINEAR", {0, 1}, {0, 0, 0, 0, 2, 0}, "VEC3");
    const auto rest = cubePositions();
    const auto at = soupOf(doc).rig->positionsAt(0, 0.25);
    EXPECT_NEAR(at[3].y, rest[3].y + 0.5, 1e-9);
}

TEST(MeshRig, MorphTargetWeightsLinearStepAndCubicSpline) {
    const auto rest = cubePositions();
    // Target 0 moves every vertex +x by 1, target 1 +y by 2.
    json doc = withTargets(test::sceneJson("cube.gltf"), 2, rest,
                           [](size_t t, glm::dvec3) { return t == 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 2, 0); });
    doc["meshes"][0]["weights"] = {0.5, 0.0};
    const PolygonSoup still = soupOf(doc);
    ASSERT_TRUE(still.rig) << "default weights deform the mesh";
    EXPECT_NEAR(still.positions[0].x, rest[0].x + 0.5, 1e-9) << "the rest pose applies the mesh's weights";

    json linear = animate(doc, 0, "weights", "LINEAR", {0, 1}, {0, 0, 1, 1}, "SCALAR");
    const auto at = soupOf(linear).rig->positionsAt(0, 0.25);
    EXPECT_NEAR(at[0].x, rest[0].x + 0.25, 1e-7);
    EXPECT_NEAR(at[0].y, rest[0].y + 0.5, 1e-7);

    // Zero tangents: smoothstep, 0.5 at the middle, 0.15625 at a quarter.
    json cubic = animate(doc, 0, "weights", "CUBICSPLINE", {0, 2},
                         {0, 0, /**/ 0, 0, /**/ 0, 0, /* key 1: */ 0, 0, /**/ 1, 0, /**/ 0, 0}, "SCALAR");
    const auto smooth = soupOf(cubic).rig->positionsAt(0, 0.5);
    EXPECT_NEAR(smooth[0].x, rest[0].x + 0.15625, 1e-7);
}

TEST(MeshRig, ASkinFollowsItsJoints) {
    json doc = test::sceneJson("cube.gltf");
    const auto rest = cubePositions();
    // Joint 0 (node 1) holds the bottom, joint 1 (node 2) the top; identity inverse binds.
    std::vector<unsigned char> joints, weights_bytes;
    std::vector<float> weights;
    for (const glm::dvec3& p : rest) {
        joints.insert(joints.end(), {uint8_t(p.y > 0 ? 1 : 0), 0, 0, 0});
        weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
    }
    doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = test::addAccessor(doc, joints, 5121, rest.size(), "VEC4");
    doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"] = addFloats(doc, weights, "VEC4");
    doc["nodes"][0]["skin"] = 0;
    doc["nodes"].push_back(json::object());
    doc["nodes"].push_back(json::object());
    doc["scenes"][0]["nodes"] = {0, 1, 2};
    doc["skins"] = {{{"joints", {1, 2}}}};
    doc = animate(doc, 2, "translation", "LINEAR", {0, 1}, {0, 0, 0, 0, 1, 0}, "VEC3");
    const PolygonSoup soup = soupOf(doc);
    ASSERT_TRUE(soup.rig);
    const auto at = soup.rig->positionsAt(0, 0.5);
    for (size_t v = 0; v < rest.size(); ++v) EXPECT_NEAR(at[v].y, rest[v].y + (rest[v].y > 0 ? 0.5 : 0.0), 1e-9) << v;

    json bad = doc;
    joints[0] = 7;
    bad["accessors"][bad["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"].get<int>()] =
        test::sceneJson("cube.gltf")["accessors"][0]; // a VEC3 float accessor where joints must be
    EXPECT_NE(errorOf(bad).find("JOINTS_0"), std::string::npos) << errorOf(bad);
    json unweighted = doc;
    unweighted["meshes"][0]["primitives"][0]["attributes"].erase("WEIGHTS_0");
    EXPECT_NE(errorOf(unweighted).find("no JOINTS_0 and WEIGHTS_0"), std::string::npos) << errorOf(unweighted);
}

TEST(MeshRig, BadAnimationsAreClearErrors) {
    const auto rest = cubePositions();
    json no_targets = animate(test::sceneJson("cube.gltf"), 0, "weights", "LINEAR", {0, 1}, {0, 1}, "SCALAR");
    EXPECT_NE(errorOf(no_targets).find("animations[0].channels[0]: animates the weights of node 0, which has no morph targets"),
              std::string::npos)
        << errorOf(no_targets);
    json doc = withTargets(test::sceneJson("cube.gltf"), 2, rest, [](size_t, glm::dvec3) { return glm::dvec3(1, 0, 0); });
    json short_weights = animate(doc, 0, "weights", "LINEAR", {0, 1}, {0, 1}, "SCALAR");
    EXPECT_NE(errorOf(short_weights).find("2 numbers for 2 keyframes (4: 1 value of 2 a keyframe)"), std::string::npos)
        << errorOf(short_weights);
    json backwards = animate(test::sceneJson("cube.gltf"), 0, "translation", "LINEAR", {1, 0}, {0, 0, 0, 1, 0, 0}, "VEC3");
    EXPECT_NE(errorOf(backwards).find("keyframe times must increase"), std::string::npos) << errorOf(backwards);
    json matrix = test::sceneJson("cube.gltf");
    matrix["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    matrix = animate(matrix, 0, "translation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0}, "VEC3");
    EXPECT_NE(errorOf(matrix).find("animates a node given by a matrix"), std::string::npos) << errorOf(matrix);
    json target_size = withTargets(test::sceneJson("cube.gltf"), 1, rest, [](size_t, glm::dvec3) { return glm::dvec3(1, 0, 0); });
    target_size["meshes"][0]["weights"] = {0.5, 0.5};
    EXPECT_NE(errorOf(target_size).find("2 morph weights for 1 targets"), std::string::npos) << errorOf(target_size);

    const PolygonSoup soup = soupOf(animate(test::sceneJson("cube.gltf"), 0, "translation", "LINEAR", {0, 1}, {0, 0, 0, 1, 0, 0}, "VEC3"));
    EXPECT_EQ(soup.rig->find("translation LINEAR", "rig.gltf"), std::optional<size_t>(0));
    EXPECT_EQ(soup.rig->find("0", "rig.gltf"), std::optional<size_t>(0));
    EXPECT_EQ(soup.rig->find("none", "rig.gltf"), std::nullopt);
    try {
        soup.rig->find("wobble", "rig.gltf");
        ADD_FAILURE() << "an unknown animation was found";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no animation 'wobble'; its animations by name (or index): 'translation LINEAR' (0), or none"), std::string::npos)
            << e.what();
    }
}

// Catmull-Clark commutes with affine maps: the limit surface of the cage moved by a morph that
// scales the mesh by (1 + w) is the rest limit surface scaled by (1 + w), through the uniform
// step's stencils too (the icosahedron's triangles are refined into quads).
TEST(MeshRig, TheMovedCagesLimitSurfaceIsTheMovedMeshs) {
    for (const char* scene : {"cube.gltf", "icosahedron.gltf"}) {
        json doc = test::sceneJson(scene);
        const std::vector<glm::dvec3> rest = soupOf(doc).positions;
        doc = withTargets(doc, 1, rest, [](size_t, glm::dvec3 p) { return p; });
        doc = animate(doc, 0, "weights", "LINEAR", {0, 1}, {0, 1}, "SCALAR");
        const std::string text = doc.dump();
        SubdivisionSurface surface =
            buildSubdivisionSurface(soupOf(doc), scene);
        ASSERT_TRUE(surface.rig) << scene;
        std::vector<LimitPoint> before;
        for (int p = 0; p < surface.limit.patchCount(); ++p) before.push_back(surface.limit.evaluate(p, 0.3, 0.7));
        surface.limit.setCagePositions(surface.cageFromSoup(surface.rig->positionsAt(0, 0.5)));
        for (int p = 0; p < surface.limit.patchCount(); ++p) {
            const LimitPoint moved = surface.limit.evaluate(p, 0.3, 0.7);
            EXPECT_NEAR(glm::distance(moved.position, 1.5 * before[size_t(p)].position), 0.0, 1e-9) << scene << " patch " << p;
            EXPECT_NEAR(glm::distance(moved.du, 1.5 * before[size_t(p)].du), 0.0, 1e-9) << scene << " patch " << p;
        }
    }
}

} // namespace
} // namespace bubble
