#include "render/camera.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace bubble {

glm::vec3 OrbitCamera::position() const {
    const glm::vec3 dir(std::cos(pitch) * std::cos(yaw), std::sin(pitch), std::cos(pitch) * std::sin(yaw));
    return target + distance * dir;
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(position(), target, glm::vec3(0, 1, 0)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
    glm::mat4 p = glm::perspectiveRH_ZO(fov_y, aspect, 0.01f * distance, 100.0f * distance);
    p[1][1] *= -1.0f;
    return p;
}

void OrbitCamera::ray(float x, float y, float aspect, glm::vec3& origin, glm::vec3& direction) const {
    const glm::mat4 inverse = glm::inverse(projection(aspect) * view());
    const glm::vec4 near = inverse * glm::vec4(x * 2 - 1, y * 2 - 1, 0, 1);
    const glm::vec4 far = inverse * glm::vec4(x * 2 - 1, y * 2 - 1, 1, 1);
    origin = glm::vec3(near) / near.w;
    direction = glm::normalize(glm::vec3(far) / far.w - origin);
}

OrbitCamera frameSphere(glm::vec3 centre, float radius) {
    OrbitCamera c;
    c.target = centre;
    c.distance = radius / std::sin(c.fov_y * 0.5f) * 1.15f;
    return c;
}

OrbitCamera cameraLookingFrom(glm::vec3 position, glm::vec3 forward, float yfov, glm::vec3 centre) {
    OrbitCamera c;
    c.fov_y = yfov;
    c.distance = std::max(glm::dot(centre - position, forward), 1e-3f);
    c.target = position + c.distance * forward;
    const glm::vec3 back = -forward;
    c.pitch = std::asin(std::clamp(back.y, -1.0f, 1.0f));
    c.yaw = std::atan2(back.z, back.x);
    return c;
}

void boundingSphere(const std::vector<glm::vec3>& points, glm::vec3& centre, float& radius) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
    centre = (lo + hi) * 0.5f;
    radius = glm::length(hi - lo) * 0.5f;
}

} // namespace bubble
