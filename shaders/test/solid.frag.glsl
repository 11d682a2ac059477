#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/foundation.h"

layout(push_constant) uniform Push { SolidPush pc; };
layout(location = 0) out vec4 color;
void main() { color = pc.color; }
