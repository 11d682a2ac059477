#pragma once
// What moves a scene's meshes over time: glTF animations of the nodes that place them
// (translation, rotation, scale), of their morph target weights, and of the joints of their
// skins. The rig gives the polygon soup's positions (world space, soup order) at any time of
// any animation; the soup's topology never changes.
#include "scene/gltf_animation.h"

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace bubble {

// One glTF animation as the rig plays it.
struct MeshAnimation {
    std::string name;      // the file's name, or "animation N"
    double duration = 0;   // its last keyframe, s
    int channels = 0;      // the channels that move a mesh (translation, rotation, scale, weights)
};

class MeshRig {
public:
    // The animations that move some mesh, in the file's order (others are left out).
    const std::vector<MeshAnimation>& animations() const { return animations_; }
    // The soup's positions `seconds` into animation `animation` (an index into animations(),
    // played in a loop; nullopt: the rest pose, every node and weight as the file gives it).
    std::vector<glm::dvec3> positionsAt(std::optional<size_t> animation, double seconds) const;
    // Which animation `name_or_index` names ("none": nullopt, a name, or its index in the
    // file); throws InputError listing the ones there are.
    std::optional<size_t> find(const std::string& name_or_index, const std::string& file) const;
    // The first animation that moves a mesh: what plays unless told otherwise.
    std::optional<size_t> firstMoving() const;

private:
    friend class RigBuilder;
    struct Node {
        int parent = -1;
        bool matrix_given = false;
        glm::dmat4 matrix{1.0};
        glm::dvec3 translation{0.0}, scale{1.0};
        glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    };
    struct Primitive {
        int node = -1;
        uint32_t first_vertex = 0; // in the soup
        std::vector<glm::dvec3> local;
        std::vector<std::vector<glm::dvec3>> targets; // morph targets' POSITION displacements
        std::vector<double> rest_weights;             // its node's weights, else its mesh's
        int skin = -1;
        std::vector<std::array<uint16_t, 4>> joints; // JOINTS_0, into the skin's joints
        std::vector<glm::dvec4> joint_weights;       // WEIGHTS_0
    };
    struct Skin {
        std::vector<int> joints; // nodes
        std::vector<glm::dmat4> inverse_bind;
    };
    struct Channel {
        int node;
        enum class Path { Translation, Rotation, Scale, Weights } path;
        AnimationCurve curve;
    };
    std::vector<Node> nodes_;
    std::vector<Primitive> primitives_;
    std::vector<Skin> skins_;
    std::vector<MeshAnimation> animations_;
    std::vector<std::vector<Channel>> channels_; // per animation
    size_t vertex_count_ = 0;
};

// The animation a run plays: `name_or_index` of the file's (find), else the rig's first that
// moves a mesh; nullopt with no rig (InputError when one was named, "none" aside).
std::optional<size_t> chooseAnimation(const MeshRig* rig, const std::optional<std::string>& name_or_index, const std::string& file);

} // namespace bubble
