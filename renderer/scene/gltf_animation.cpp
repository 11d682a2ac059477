#include "scene/gltf_animation.h"

#include "scene/gltf_model.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace bubble {

std::vector<double> accessorFloats(const gltf::Validator& check, int index, const std::string& where, int type) {
    const gltf::Validator::View v = check.accessor(index, where, {type}, {TINYGLTF_COMPONENT_TYPE_FLOAT});
    std::vector<double> out;
    out.reserve(v.count * size_t(v.components));
    for (size_t e = 0; e < v.count; ++e)
        for (int c = 0; c < v.components; ++c) {
            float x;
            std::memcpy(&x, v.base + e * v.stride + size_t(c) * sizeof(float), sizeof x);
            if (!std::isfinite(x)) check.fail(where, "accessor " + std::to_string(index) + " holds a non-finite number");
            out.push_back(x);
        }
    return out;
}

AnimationCurve readAnimationCurve(const gltf::Validator& check, const tinygltf::Model& model, size_t animation, int sampler,
                                  int type, size_t width, bool rotation, const std::string& where) {
    const tinygltf::Animation& a = model.animations[animation];
    if (sampler < 0 || size_t(sampler) >= a.samplers.size())
        check.fail(where, "sampler " + std::to_string(sampler) + " does not exist (" + std::to_string(a.samplers.size()) +
                              " samplers)");
    const tinygltf::AnimationSampler& s = a.samplers[size_t(sampler)];
    const std::string name = "animations[" + std::to_string(animation) + "].samplers[" + std::to_string(sampler) + "]";
    AnimationCurve curve;
    curve.rotation = rotation;
    curve.width = width;
    if (s.interpolation == "STEP") curve.interpolation = AnimationCurve::Interpolation::Step;
    else if (s.interpolation == "CUBICSPLINE") curve.interpolation = AnimationCurve::Interpolation::CubicSpline;
    else if (s.interpolation.empty() || s.interpolation == "LINEAR") curve.interpolation = AnimationCurve::Interpolation::Linear;
    else check.fail(name, "interpolation '" + s.interpolation + "' is not LINEAR, STEP or CUBICSPLINE");
    curve.times = accessorFloats(check, s.input, name + ".input", TINYGLTF_TYPE_SCALAR);
    for (size_t k = 1; k < curve.times.size(); ++k)
        if (!(curve.times[k] > curve.times[k - 1])) check.fail(name + ".input", "keyframe times must increase");
    if (curve.times.front() < 0) check.fail(name + ".input", "keyframe times must not be negative");
    curve.values = accessorFloats(check, s.output, name + ".output", type);
    const size_t per_key = curve.interpolation == AnimationCurve::Interpolation::CubicSpline ? 3 : 1;
    const size_t needed = curve.times.size() * per_key * width;
    if (width == 0 || curve.values.size() != needed)
        check.fail(name + ".output", std::to_string(curve.values.size()) + " numbers for " + std::to_string(curve.times.size()) +
                                         " keyframes (" + std::to_string(needed) + ": " + std::to_string(per_key) + " value" +
                                         (per_key > 1 ? "s" : "") + " of " + std::to_string(width) + " a keyframe)");
    return curve;
}

std::vector<double> AnimationCurve::at(double seconds) const {
    const bool cubic = interpolation == Interpolation::CubicSpline;
    auto value = [&](size_t k, size_t c) { return values[(cubic ? 3 * k + 1 : k) * width + c]; };
    std::vector<double> out(width);
    auto held = [&](size_t k) {
        for (size_t c = 0; c < width; ++c) out[c] = value(k, c);
    };
    if (seconds <= times.front()) held(0);
    else if (seconds >= times.back()) held(times.size() - 1);
    else {
        const size_t k = size_t(std::upper_bound(times.begin(), times.end(), seconds) - times.begin()) - 1;
        const double span = times[k + 1] - times[k], s = (seconds - times[k]) / span;
        if (interpolation == Interpolation::Step) held(k);
        else if (interpolation == Interpolation::Linear && rotation) {
            const glm::dquat a(value(k, 3), value(k, 0), value(k, 1), value(k, 2));
            const glm::dquat b(value(k + 1, 3), value(k + 1, 0), value(k + 1, 1), value(k + 1, 2));
            const glm::dquat q = glm::slerp(a, b, s);
            out = {q.x, q.y, q.z, q.w};
        } else if (interpolation == Interpolation::Linear) {
            for (size_t c = 0; c < width; ++c) out[c] = value(k, c) + (value(k + 1, c) - value(k, c)) * s;
        } else {
            const double s2 = s * s, s3 = s2 * s;
            for (size_t c = 0; c < width; ++c) {
                const double out_tangent = values[(3 * k + 2) * width + c], in_tangent = values[(3 * (k + 1)) * width + c];
                out[c] = (2 * s3 - 3 * s2 + 1) * value(k, c) + (s3 - 2 * s2 + s) * span * out_tangent +
                         (-2 * s3 + 3 * s2) * value(k + 1, c) + (s3 - s2) * span * in_tangent;
            }
        }
    }
    if (rotation) {
        const double length = std::sqrt(out[0] * out[0] + out[1] * out[1] + out[2] * out[2] + out[3] * out[3]);
        if (length > 1e-12)
            for (double& x : out) x /= length;
    }
    return out;
}

} // namespace bubble
