#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/foundation.h"

// Vertices 0-2: a full-screen triangle (the sky); 3-5: the turning RGB triangle.
layout(push_constant) uniform Push { TestCardPush pc; };
layout(location = 0) out vec3 color;
layout(location = 1) out float sky_t;
layout(location = 2) flat out int is_sky;

void main() {
    if (gl_VertexIndex < 3) {
        vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2) * 2.0 - 1.0;
        gl_Position = vec4(p, 0.5, 1.0);
        sky_t = p.y * 0.5 + 0.5; // 0 at the top of the image, 1 at the bottom
        color = vec3(0.0);
        is_sky = 1;
        return;
    }
    int k = gl_VertexIndex - 3;
    float a = pc.angle + float(k) * 2.0943951; // 120 degrees apart
    vec2 p = 0.6 * vec2(sin(a), -cos(a));
    gl_Position = vec4(p.x / pc.aspect, p.y, 0.25, 1.0);
    color = vec3(k == 0, k == 1, k == 2);
    sky_t = 0.0;
    is_sky = 0;
}
