#pragma once
// glTF animation samplers: keyframe times and values, played with LINEAR (quaternions by
// slerp), STEP or CUBICSPLINE (glTF's Hermite spline with each key's tangents) interpolation.
// The camera's animation and a film's animated mesh both read them.
#include <cstddef>
#include <string>
#include <vector>

namespace tinygltf {
class Model;
}
namespace bubble::gltf {
class Validator;
}

namespace bubble {

struct AnimationCurve {
    enum class Interpolation { Linear, Step, CubicSpline };
    Interpolation interpolation = Interpolation::Linear;
    bool rotation = false; // a quaternion x, y, z, w: LINEAR slerps, every result is normalised
    size_t width = 0;      // numbers per value (3 for a translation, the target count for weights)
    std::vector<double> times; // increasing, seconds
    // `width` numbers per key; CUBICSPLINE: in-tangent, value, out-tangent per key.
    std::vector<double> values;

    // The value at `seconds`, held before the first key and after the last.
    std::vector<double> at(double seconds) const;
    double end() const { return times.back(); }
};

// The floats of accessor `index` of type `type` (float components only), each finite.
std::vector<double> accessorFloats(const gltf::Validator& check, int index, const std::string& where, int type);

// Sampler `sampler` of animation `animation` as `width` numbers per value (a value's accessor
// type `type`: VEC3, VEC4 or SCALAR for weights), checked: times increasing, as many values as
// keys (three each for CUBICSPLINE). `where` names the channel that uses it.
AnimationCurve readAnimationCurve(const gltf::Validator& check, const tinygltf::Model& model, size_t animation, int sampler,
                                  int type, size_t width, bool rotation, const std::string& where);

} // namespace bubble
