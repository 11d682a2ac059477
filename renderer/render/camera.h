#pragma once
// An orbit camera around a target: what the viewer drags and `render --orbit` turns.
#include <glm/glm.hpp>

#include <vector>

namespace bubble {

struct OrbitCamera {
    glm::vec3 target{0.0f};
    float distance = 4.0f;
    float yaw = 0.6f;   // radians about +y
    float pitch = 0.12f; // radians above the horizon
    float fov_y = 0.75f; // radians

    glm::vec3 position() const;
    glm::mat4 view() const;
    // Vulkan clip space: y down, depth 0..1.
    glm::mat4 projection(float aspect) const;
    // The world-space ray through a pixel (x, y in [0,1], y down).
    void ray(float x, float y, float aspect, glm::vec3& origin, glm::vec3& direction) const;
};

// Frames a bounding sphere.
OrbitCamera frameSphere(glm::vec3 centre, float radius);
// A camera at `position` looking along `forward` (unit), orbiting the point nearest `centre`
// on its line of sight.
OrbitCamera cameraLookingFrom(glm::vec3 position, glm::vec3 forward, float yfov, glm::vec3 centre);
// The bounding sphere of points (the box's centre and half diagonal).
void boundingSphere(const std::vector<glm::vec3>& points, glm::vec3& centre, float& radius);

} // namespace bubble
