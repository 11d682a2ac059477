#include "scene/mesh_rig.h"

#include "scene/gltf_model.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>

namespace bubble {

namespace {

std::string indexed(const char* what, size_t i) { return std::string(what) + "[" + std::to_string(i) + "]"; }

// Accessor `index` as `components` numbers per element, from float or (normalized) unsigned
// byte/short components.
std::vector<double> accessorNumbers(const gltf::Validator& check, int index, const std::string& where, int type,
                                    std::initializer_list<int> components, bool normalized) {
    const gltf::Validator::View v = check.accessor(index, where, {type}, components);
    std::vector<double> out;
    out.reserve(v.count * size_t(v.components));
    for (size_t e = 0; e < v.count; ++e)
        for (int c = 0; c < v.components; ++c) {
            const unsigned char* p = v.base + e * v.stride;
            double x;
            switch (v.component_type) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: x = p[c] / (normalized ? 255.0 : 1.0); break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                uint16_t s;
                std::memcpy(&s, p + 2 * c, 2);
                x = s / (normalized ? 65535.0 : 1.0);
                break;
            }
            default: {
                float f;
                std::memcpy(&f, p + 4 * c, 4);
                if (!std::isfinite(f)) check.fail(where, "accessor " + std::to_string(index) + " holds a non-finite number");
                x = f;
            }
            }
            out.push_back(x);
        }
    return out;
}

std::vector<glm::dvec3> vec3s(const std::vector<double>& numbers) {
    std::vector<glm::dvec3> out(numbers.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {numbers[3 * i], numbers[3 * i + 1], numbers[3 * i + 2]};
    return out;
}

} // namespace

// Reads what moves the placed primitives: their morph targets, skins, and every animation
// channel on a node that places a mesh, a joint, or an ancestor of either.
class RigBuilder {
public:
    RigBuilder(const gltf::Validator& check, const tinygltf::Model& model) : check_(check), model_(model) {}

    std::shared_ptr<const MeshRig> build(const std::vector<gltf::PlacedPrimitive>& placed, size_t vertex_count) {
        rig_.vertex_count_ = vertex_count;
        readNodes();
        bool deforms = false;
        for (const gltf::PlacedPrimitive& p : placed) deforms |= readPrimitive(p);
        std::vector<bool> moves(model_.nodes.size(), false); // what an animation of the node moves a mesh through
        auto mark = [&](int node) {
            for (int n = node; n >= 0; n = rig_.nodes_[size_t(n)].parent) moves[size_t(n)] = true;
        };
        for (const auto& p : rig_.primitives_) {
            if (p.skin >= 0)
                for (int joint : rig_.skins_[size_t(p.skin)].joints) mark(joint);
            else mark(p.node);
        }
        for (size_t a = 0; a < model_.animations.size(); ++a) readAnimation(a, moves);
        for (const MeshAnimation& a : rig_.animations_) deforms |= a.channels > 0;
        if (!deforms) return nullptr;
        return std::make_shared<const MeshRig>(std::move(rig_));
    }

private:
    void readNodes() {
        rig_.nodes_.resize(model_.nodes.size());
        for (size_t i = 0; i < model_.nodes.size(); ++i) {
            const tinygltf::Node& n = model_.nodes[i];
            MeshRig::Node& out = rig_.nodes_[i];
            const std::string where = indexed("nodes", i);
            for (int c : n.children) {
                if (c < 0 || size_t(c) >= model_.nodes.size()) check_.fail(where, "child " + std::to_string(c) + " does not exist");
                if (rig_.nodes_[size_t(c)].parent >= 0) check_.fail(indexed("nodes", size_t(c)), "has two parents");
                rig_.nodes_[size_t(c)].parent = int(i);
            }
            gltf::localTransform(check_, n, where); // checks every number
            out.matrix_given = !n.matrix.empty();
            if (out.matrix_given) out.matrix = glm::make_mat4(n.matrix.data());
            if (n.translation.size() == 3) out.translation = {n.translation[0], n.translation[1], n.translation[2]};
            if (n.rotation.size() == 4) out.rotation = glm::normalize(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
            if (n.scale.size() == 3) out.scale = {n.scale[0], n.scale[1], n.scale[2]};
        }
        // Joints may lie outside the scene's tree, where nothing has checked for cycles: each node's
        // way up is walked once (0 unvisited, 1 on the walk, 2 known to reach a root).
        std::vector<uint8_t> state(rig_.nodes_.size(), 0);
        std::vector<int> walk;
        for (size_t i = 0; i < rig_.nodes_.size(); ++i) {
            walk.clear();
            int n = int(i);
            for (; n >= 0 && state[size_t(n)] == 0; n = rig_.nodes_[size_t(n)].parent) {
                state[size_t(n)] = 1;
                walk.push_back(n);
            }
            if (n >= 0 && state[size_t(n)] == 1) check_.fail(indexed("nodes", size_t(n)), "is its own ancestor (a cycle of children)");
            for (int w : walk) state[size_t(w)] = 2;
        }
    }

    // True when the primitive has morph targets or a skin.
    bool readPrimitive(const gltf::PlacedPrimitive& placed) {
        const tinygltf::Mesh& mesh = model_.meshes[size_t(placed.mesh)];
        const tinygltf::Primitive& prim = mesh.primitives[placed.primitive];
        const std::string where = indexed("meshes", size_t(placed.mesh)) + "." + indexed("primitives", placed.primitive);
        MeshRig::Primitive out;
        out.node = placed.node;
        out.first_vertex = placed.first_vertex;
        out.local = vec3s(accessorNumbers(check_, prim.attributes.at("POSITION"), where + ".attributes.POSITION", TINYGLTF_TYPE_VEC3,
                                          {TINYGLTF_COMPONENT_TYPE_FLOAT}, false));
        const size_t count = out.local.size();
        for (size_t t = 0; t < prim.targets.size(); ++t) {
            const std::string target = where + "." + indexed("targets", t);
            const auto position = prim.targets[t].find("POSITION");
            if (position == prim.targets[t].end()) { // a target of normals alone moves nothing
                out.targets.emplace_back(count, glm::dvec3(0.0));
                continue;
            }
            out.targets.push_back(vec3s(accessorNumbers(check_, position->second, target + ".POSITION", TINYGLTF_TYPE_VEC3,
                                                        {TINYGLTF_COMPONENT_TYPE_FLOAT}, false)));
            if (out.targets.back().size() != count)
                check_.fail(target + ".POSITION", std::to_string(out.targets.back().size()) + " displacements for " +
                                                      std::to_string(count) + " vertices");
        }
        if (!out.targets.empty()) { // the node's weights, else its mesh's, else none
            out.rest_weights = placed.node >= 0 ? model_.nodes[size_t(placed.node)].weights : std::vector<double>{};
            if (out.rest_weights.empty()) out.rest_weights = mesh.weights;
            if (out.rest_weights.empty()) out.rest_weights.assign(out.targets.size(), 0.0);
            if (out.rest_weights.size() != out.targets.size())
                check_.fail(placed.node >= 0 ? indexed("nodes", size_t(placed.node)) : indexed("meshes", size_t(placed.mesh)),
                            std::to_string(out.rest_weights.size()) + " morph weights for " + std::to_string(out.targets.size()) +
                                " targets");
            if (placed.node >= 0) targets_of_node_[placed.node] = out.targets.size();
        }
        const int skin = placed.node >= 0 ? model_.nodes[size_t(placed.node)].skin : -1;
        if (skin >= 0) readSkin(skin, prim, where, out);
        const bool deforms = !out.targets.empty() || out.skin >= 0;
        rig_.primitives_.push_back(std::move(out));
        return deforms;
    }

    void readSkin(int skin, const tinygltf::Primitive& prim, const std::string& where, MeshRig::Primitive& out) {
        if (size_t(skin) >= model_.skins.size())
            check_.fail(indexed("nodes", size_t(out.node)), "skin " + std::to_string(skin) + " does not exist");
        const tinygltf::Skin& s = model_.skins[size_t(skin)];
        const std::string skin_where = indexed("skins", size_t(skin));
        if (skin_index_.count(skin) == 0) {
            MeshRig::Skin read;
            if (s.joints.empty()) check_.fail(skin_where, "has no joints");
            for (int j : s.joints)
                if (j < 0 || size_t(j) >= model_.nodes.size()) check_.fail(skin_where, "joint " + std::to_string(j) + " does not exist");
            read.joints = s.joints;
            read.inverse_bind.assign(s.joints.size(), glm::dmat4(1.0));
            if (s.inverseBindMatrices >= 0) {
                const std::vector<double> m = accessorNumbers(check_, s.inverseBindMatrices, skin_where + ".inverseBindMatrices",
                                                              TINYGLTF_TYPE_MAT4, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false);
                if (m.size() != 16 * s.joints.size())
                    check_.fail(skin_where + ".inverseBindMatrices", std::to_string(m.size() / 16) + " matrices for " +
                                                                         std::to_string(s.joints.size()) + " joints");
                for (size_t j = 0; j < s.joints.size(); ++j) read.inverse_bind[j] = glm::make_mat4(&m[16 * j]);
            }
            skin_index_[skin] = int(rig_.skins_.size());
            rig_.skins_.push_back(std::move(read));
        }
        out.skin = skin_index_[skin];
        const size_t joint_count = rig_.skins_[size_t(out.skin)].joints.size();
        const size_t count = out.local.size();
        std::vector<std::array<uint16_t, 4>> joints(count, {0, 0, 0, 0});
        std::vector<glm::dvec4> weights(count, glm::dvec4(0.0));
        const auto j = prim.attributes.find("JOINTS_0"), w = prim.attributes.find("WEIGHTS_0");
        if (j == prim.attributes.end() || w == prim.attributes.end())
            check_.fail(where, "is skinned (its node has a skin) but has no JOINTS_0 and WEIGHTS_0");
        if (prim.attributes.count("JOINTS_1"))
            check_.fail(where + ".attributes.JOINTS_1", "more than four joints a vertex are not supported");
        const std::vector<double> js = accessorNumbers(check_, j->second, where + ".attributes.JOINTS_0", TINYGLTF_TYPE_VEC4,
                                                       {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT}, false);
        const std::vector<double> ws = accessorNumbers(check_, w->second, where + ".attributes.WEIGHTS_0", TINYGLTF_TYPE_VEC4,
                                                       {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                        TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                                       true);
        if (js.size() != 4 * count || ws.size() != 4 * count)
            check_.fail(where, "JOINTS_0 and WEIGHTS_0 must have one element per vertex (" + std::to_string(count) + ")");
        for (size_t v = 0; v < count; ++v) {
            double sum = 0;
            for (int k = 0; k < 4; ++k) {
                joints[v][size_t(k)] = uint16_t(js[4 * v + size_t(k)]);
                weights[v][k] = ws[4 * v + size_t(k)];
                if (weights[v][k] < 0) check_.fail(where + ".attributes.WEIGHTS_0", "vertex " + std::to_string(v) + " has a negative weight");
                if (weights[v][k] > 0 && joints[v][size_t(k)] >= joint_count)
                    check_.fail(where + ".attributes.JOINTS_0", "vertex " + std::to_string(v) + " names joint " +
                                                                    std::to_string(joints[v][size_t(k)]) + " of " +
                                                                    std::to_string(joint_count));
                sum += weights[v][k];
            }
            if (!(sum > 0)) check_.fail(where + ".attributes.WEIGHTS_0", "vertex " + std::to_string(v) + " has no joint weight");
            weights[v] /= sum;
        }
        out.joints = std::move(joints);
        out.joint_weights = std::move(weights);
    }

    void readAnimation(size_t a, const std::vector<bool>& moves) {
        const tinygltf::Animation& animation = model_.animations[a];
        MeshAnimation out;
        out.name = animation.name.empty() ? "animation " + std::to_string(a) : animation.name;
        std::vector<MeshRig::Channel> channels;
        for (size_t c = 0; c < animation.channels.size(); ++c) {
            const tinygltf::AnimationChannel& ch = animation.channels[c];
            const std::string where = indexed("animations", a) + "." + indexed("channels", c);
            if (ch.target_node < 0 || size_t(ch.target_node) >= model_.nodes.size() || !moves[size_t(ch.target_node)]) continue;
            using Path = MeshRig::Channel::Path;
            MeshRig::Channel channel{ch.target_node, Path::Translation, {}};
            int type = TINYGLTF_TYPE_VEC3;
            size_t width = 3;
            if (ch.target_path == "rotation") channel.path = Path::Rotation, type = TINYGLTF_TYPE_VEC4, width = 4;
            else if (ch.target_path == "scale") channel.path = Path::Scale;
            else if (ch.target_path == "weights") {
                channel.path = Path::Weights, type = TINYGLTF_TYPE_SCALAR;
                const auto targets = targets_of_node_.find(ch.target_node);
                if (targets == targets_of_node_.end())
                    check_.fail(where, "animates the weights of node " + std::to_string(ch.target_node) + ", which has no morph targets");
                width = targets->second;
            } else if (ch.target_path != "translation") continue; // a path bubble does not read (an extension's)
            if (rig_.nodes_[size_t(ch.target_node)].matrix_given && channel.path != Path::Weights)
                check_.fail(where, "animates a node given by a matrix (glTF: animated nodes use translation, rotation, scale)");
            channel.curve = readAnimationCurve(check_, model_, a, ch.sampler, type, width, channel.path == Path::Rotation, where);
            out.duration = std::max(out.duration, channel.curve.end());
            channels.push_back(std::move(channel));
        }
        out.channels = int(channels.size());
        rig_.animations_.push_back(std::move(out));
        rig_.channels_.push_back(std::move(channels));
    }

    const gltf::Validator& check_;
    const tinygltf::Model& model_;
    MeshRig rig_;
    std::map<int, int> skin_index_;          // file skin -> rig skin
    std::map<int, size_t> targets_of_node_;  // node -> its mesh's morph target count
};

std::vector<glm::dvec3> MeshRig::positionsAt(std::optional<size_t> animation, double seconds) const {
    // The nodes' local transforms and weights at `seconds`.
    std::vector<Node> posed = nodes_;
    std::vector<std::vector<double>> weights(posed.size()); // animated morph weights
    const double duration = animation ? animations_[*animation].duration : 0.0;
    if (duration > 0) seconds = std::fmod(std::max(seconds, 0.0), duration);
    if (animation)
        for (const Channel& c : channels_[*animation]) {
            const std::vector<double> v = c.curve.at(seconds);
            Node& n = posed[size_t(c.node)];
            switch (c.path) {
            case Channel::Path::Translation: n.translation = {v[0], v[1], v[2]}; break;
            case Channel::Path::Rotation:
                if (glm::length(glm::dvec4(v[0], v[1], v[2], v[3])) > 1e-12) n.rotation = glm::dquat(v[3], v[0], v[1], v[2]);
                break;
            case Channel::Path::Scale: n.scale = {v[0], v[1], v[2]}; break;
            case Channel::Path::Weights: weights[size_t(c.node)] = v; break;
            }
        }
    std::vector<glm::dmat4> world(posed.size());
    std::vector<bool> known(posed.size(), false);
    // A node's world transform, its unknown ancestors' found first (no recursion: a file's chain
    // of nodes may be deep).
    std::vector<int> chain;
    auto worldOf = [&](int node) -> const glm::dmat4& {
        chain.clear();
        for (int n = node; n >= 0 && !known[size_t(n)]; n = posed[size_t(n)].parent) chain.push_back(n);
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const Node& n = posed[size_t(*it)];
            const glm::dmat4 local = n.matrix_given ? n.matrix
                                                    : glm::translate(glm::dmat4(1.0), n.translation) * glm::mat4_cast(n.rotation) *
                                                          glm::scale(glm::dmat4(1.0), n.scale);
            world[size_t(*it)] = n.parent >= 0 ? world[size_t(n.parent)] * local : local;
            known[size_t(*it)] = true;
        }
        return world[size_t(node)];
    };
    std::vector<glm::dvec3> out(vertex_count_);
    for (const Primitive& p : primitives_) {
        const std::vector<double>& w = p.node >= 0 && !weights[size_t(p.node)].empty() ? weights[size_t(p.node)] : p.rest_weights;
        std::vector<glm::dmat4> joint_matrices;
        if (p.skin >= 0) {
            const Skin& skin = skins_[size_t(p.skin)];
            for (size_t j = 0; j < skin.joints.size(); ++j) joint_matrices.push_back(worldOf(skin.joints[j]) * skin.inverse_bind[j]);
        }
        const glm::dmat4 placement = p.node >= 0 ? worldOf(p.node) : glm::dmat4(1.0);
        for (size_t v = 0; v < p.local.size(); ++v) {
            glm::dvec3 local = p.local[v];
            for (size_t t = 0; t < p.targets.size(); ++t) local += w[t] * p.targets[t][v];
            glm::dmat4 m = placement;
            if (p.skin >= 0) { // a skinned mesh follows its joints alone (glTF: its node's transform is ignored)
                m = glm::dmat4(0.0);
                for (int k = 0; k < 4; ++k)
                    if (p.joint_weights[v][k] > 0) m += p.joint_weights[v][k] * joint_matrices[p.joints[v][size_t(k)]];
            }
            out[p.first_vertex + v] = glm::dvec3(m * glm::dvec4(local, 1.0));
        }
    }
    return out;
}

std::optional<size_t> MeshRig::firstMoving() const {
    for (size_t a = 0; a < animations_.size(); ++a)
        if (animations_[a].channels > 0) return a;
    return std::nullopt;
}

std::optional<size_t> MeshRig::find(const std::string& name_or_index, const std::string& file) const {
    if (name_or_index == "none") return std::nullopt;
    std::string names;
    for (size_t a = 0; a < animations_.size(); ++a) {
        if (animations_[a].name == name_or_index || std::to_string(a) == name_or_index) return a;
        names += (names.empty() ? "" : ", ") + std::string("'") + animations_[a].name + "' (" + std::to_string(a) + ")";
    }
    throw InputError(file + ": no animation '" + name_or_index + "'; its animations by name (or index): " +
                     (names.empty() ? "none" : names) + ", or none");
}

std::optional<size_t> chooseAnimation(const MeshRig* rig, const std::optional<std::string>& name_or_index, const std::string& file) {
    if (rig) return name_or_index ? rig->find(*name_or_index, file) : rig->firstMoving();
    if (name_or_index && *name_or_index != "none")
        throw InputError(file + ": no animation '" + *name_or_index + "' (nothing in it moves the mesh)");
    return std::nullopt;
}

namespace gltf {

std::shared_ptr<const MeshRig> buildMeshRig(const Validator& check, const tinygltf::Model& model,
                                            const std::vector<PlacedPrimitive>& placed, size_t vertex_count) {
    return RigBuilder(check, model).build(placed, vertex_count);
}

} // namespace gltf

} // namespace bubble
