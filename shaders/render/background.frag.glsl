#version 450
// The background drawn once into a single-sampled image (sky.frag), copied into the frame's
// target: the same value in every sample, as the sky drawn there would give (it is shaded once
// per pixel), at a fraction of its cost when the camera has not moved.
layout(set = 0, binding = 0) uniform sampler2D background;
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 color;
void main() { color = texelFetch(background, ivec2(gl_FragCoord.xy), 0); }
