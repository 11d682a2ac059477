// Layouts of the render passes (sky, bubble film, tone map), shared by C++ and GLSL.
#ifndef BUBBLE_COMMON_RENDER_H
#define BUBBLE_COMMON_RENDER_H
#include "gpu_types.h"

BUBBLE_GPU_BEGIN

// 128 bytes.
struct BubblePush {
    mat4 view_proj;
    vec4 camera;    // world position, w: exposure (sky pass) / unused
    vec4 sun;       // direction towards the sun (xyz), radiance scale (w)
    vec4 lut_info;  // film tables: W, H, max thickness nm, texels per nm (for the prefilter)
    uint n;         // fluid cells per patch side
    uint tess;      // quads per patch side of the tessellation
    float thickness_scale; // multiplies the fluid's thickness (1)
    uint pad0;
};

// The droplets a bursting film sheds (burst_kernels.h's burstDroplet), drawn as spheres facing
// the camera: instance k reads the drawn state at first + k.
struct DropletPush {
    mat4 view_proj;
    vec4 camera;     // world position; w: the smallest radius drawn, in scene units per unit of distance (a pixel or so)
    vec4 sun;        // direction towards the sun (xyz), radiance scale (w)
    uint first;
    uint pad0, pad1, pad2;
};

// What every pass looks the environment up with (a uniform buffer at binding 5 of the
// bubble's set, environment.h): its turn about +y and its brightness, and what it holds.
struct EnvironmentUniform {
    vec4 turn;   // cos and sin of the turn, intensity, -
    vec4 views;  // the debug views' full scales: thickness (nm), speed (scene units / s)
    vec4 sun_colour; // the sun highlight's tint (rgb, luminance 1)
    uint flags;  // kNoGround, kTransparentBackground, kUnitBackground
    uint pad0, pad1, pad2;
};

struct SkyPush {
    mat4 inverse_view_proj;
    vec4 camera;
    vec4 sun;
};

// What the film shows, a constant of its pipeline (bubble.frag): bits 0-7 the view (0 shaded,
// 1 thickness, 2 velocity, 3 patches, 4 k_r, then the compositing passes below); kBurstDrawn:
// the state is a burst's drawn one (its w: the front's signed distance).
BUBBLE_CONST uint kBurstDrawn = 512u;
// The sun's highlight in passes of its own (bubble_renderer.cpp): kHighlightApart, the film
// without it; kHighlightOnly, the highlight alone, added over the film's side just drawn (each
// clamped to half of kMaxRadiance, so their sum stays within it).
BUBBLE_CONST uint kHighlightApart = 1024u;
BUBBLE_CONST uint kHighlightOnly = 2048u;
// The sun's lobe on the film: 400 dot(r, sun)^400 sun radiance, r the mirror direction, cut
// where it falls below kHighlightCut (the renderer finds the triangles it can reach from that).
BUBBLE_CONST float kHighlightExponent = 400.0;
BUBBLE_CONST float kHighlightCut = 1e-4;
// The view numbers of the compositing passes.
BUBBLE_CONST uint kPassThickness = 5u;    // nm
BUBBLE_CONST uint kPassNormal = 6u;       // world, towards the camera
BUBBLE_CONST uint kPassDepth = 7u;        // distance along the view axis, scene units
BUBBLE_CONST uint kPassTransmission = 8u; // per channel, of both sides
BUBBLE_CONST uint kNoGround = 2u;              // the procedural sky without its floor and pillars
BUBBLE_CONST uint kTransparentBackground = 4u; // the background is not drawn: alpha is the film's coverage
BUBBLE_CONST uint kUnitBackground = 8u;        // the background is one in every channel (the transmission pass)
// The most radiance a pass writes into the RGBA16F target: the film's and the background's
// sum stays below the half-float maximum (65504), so a sun brighter than that gives a
// saturated pixel, never Inf or NaN.
BUBBLE_CONST float kMaxRadiance = 32000.0;

struct TonemapPush {
    float exposure;
    uint mode; // 0 filmic (ACES fit), 1 clamp
};

BUBBLE_GPU_END
#endif
