#version 450
#extension GL_GOOGLE_include_directive : require
#include "common/render.h"
#include "common/film_lut.h"
#include "common/fluid.h"
#include "common/colormap.h"
#include "environment.h"

// The film: L = L_t (1 - k_r) + L_r k_r per channel. The framebuffer holds L_t (what lies
// behind); dual-source blending multiplies it by the second output, the transmittance.
// L_r: the environment in the mirror direction times the per-channel k_r, plus the sun's
// spectral highlight from its table.
layout(set = 0, binding = 7) uniform samplerBuffer cells; // the state's cells
layout(set = 0, binding = 1) uniform sampler2D highlight_lut;
layout(set = 0, binding = 2) uniform sampler2D environment_lut;
layout(push_constant) uniform Push { BubblePush pc; };
// What the film shows (render.h): one pipeline each, so that only its own view's code runs.
layout(constant_id = 1) const uint kFilmView = 0u;
layout(location = 0) centroid in vec3 world;
layout(location = 1) centroid in vec3 normal_in;
layout(location = 2) centroid in vec2 uv;
layout(location = 3) flat in int patch_id;
layout(location = 4) centroid in vec3 tangent_u;
layout(location = 5) centroid in vec3 tangent_v;
layout(location = 6) flat in uint colour_index; // differs between neighbouring patches
layout(location = 0, index = 0) out vec4 radiance;
layout(location = 0, index = 1) out vec4 transmittance;

// Bilinear fluid state from the grid (the ghost ring makes it seamless across patches), and
// its gradient in the patch's (u, v).
vec4 fluidAt(int p, vec2 at, out vec4 ds_du, out vec4 ds_dv) {
    float fn = float(pc.n);
    int stride = fluidStride(pc.n);
    vec2 g = clamp(at * fn - 0.5, vec2(-1.0), vec2(fn));
    vec2 g0 = min(floor(g), vec2(fn - 1.0));
    vec2 t = g - g0;
    int i = fluidIndex(pc.n, p, int(g0.x), int(g0.y));
    vec4 s00 = texelFetch(cells, i), s10 = texelFetch(cells, i + 1);
    vec4 s01 = texelFetch(cells, i + stride), s11 = texelFetch(cells, i + stride + 1);
    ds_du = fn * mix(s10 - s00, s11 - s01, t.y);
    ds_dv = fn * mix(s01 - s00, s11 - s10, t.x);
    return mix(mix(s00, s10, t.x), mix(s01, s11, t.x), t.y);
}

// x^400 (kHighlightExponent) = x^256 x^128 x^16, by squaring (environment.h).
float power400(float x) {
    float x8 = power8(x), x16 = x8 * x8, x128 = power8(x16);
    return x128 * x128 * x128 * x16;
}

vec3 hue(float t) { return clamp(abs(fract(t + vec3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0); }

void main() {
    vec3 n = normalize(normal_in);
    if (!gl_FrontFacing) n = -n; // the inside of the film seen from within
    vec3 view = normalize(pc.camera.xyz - world);
    float cos_theta = clamp(dot(n, view), 0.0, 1.0);
    vec4 ds_du, ds_dv;
    vec4 fluid = fluidAt(patch_id, uv, ds_du, ds_dv);
    vec2 dh_duv = vec2(ds_du.z, ds_dv.z);
    float h = max(fluid.z * pc.thickness_scale, 0.0);
    // Prefilter along thickness: the level whose texels span the thickness one pixel covers.
    // The footprint comes from the derivatives of the interpolated uv (valid in helper lanes)
    // and the grid's gradient, not from derivatives of data read per pixel.
    vec2 duv = fwidth(uv);
    float footprint_nm = (abs(dh_duv.x) * duv.x + abs(dh_duv.y) * duv.y) * pc.thickness_scale;
    float lod = log2(max(footprint_nm * pc.lut_info.w, 1.0));
    vec2 lut_uv = filmLutUv(h, cos_theta, pc.lut_info);
    vec3 kr = textureLod(environment_lut, lut_uv, lod).rgb;
    vec3 reflected = reflect(-view, n);
    vec3 surroundings = sceneEnvironment(reflected, pc.sun.xyz, 0.0);
    // The lobe's tail below a radiance of 1e-4 is cut; there the table is read at its finest
    // level (and multiplied by zero): one level's texels instead of a blend of two.
    float lobe = power400(max(dot(reflected, pc.sun.xyz), 0.0)) * kHighlightExponent * pc.sun.w;
    if (!(lobe > kHighlightCut)) lobe = 0.0;
    vec3 highlight = vec3(0.0);
    if ((kFilmView & kHighlightApart) == 0u)
        highlight = textureLod(highlight_lut, lut_uv, lobe > 0.0 ? lod : 0.0).rgb * lobe * env.sun_colour.rgb;
    // Alpha: the film's coverage, the light it takes from what is behind (over a transparent
    // background, premultiplied).
    float cover = dot(kr, vec3(1.0 / 3.0));
    const float max_radiance = (kFilmView & (kHighlightApart | kHighlightOnly)) != 0u ? 0.5 * kMaxRadiance : kMaxRadiance;
    radiance = vec4(clamp(surroundings * kr + highlight, vec3(0.0), vec3(max_radiance)), cover);
    transmittance = vec4(1.0 - kr, 1.0 - cover);
    if ((kFilmView & kHighlightOnly) != 0u) { // added to what the side's own pass left
        radiance = vec4(clamp(highlight, vec3(0.0), vec3(max_radiance)), 0.0);
        transmittance = vec4(1.0);
    }
    const uint view_mode = kFilmView & 0xffu;
    // Debug views: thickness on the colour map over [0, full scale]; the velocity in world space
    // (direction as colour, brightness its speed over the full scale: no seam at patch edges);
    // patches in colours that differ from their neighbours'.
    // (Display colours, written linear: the frame's sRGB encoding gives them back.)
    if (view_mode == 1u) { radiance = vec4(pow(cubehelix(h / env.views.x), vec3(2.2)), 1.0); transmittance = vec4(0.0); }
    if (view_mode == 2u) {
        vec3 velocity = fluid.x * tangent_u + fluid.y * tangent_v;
        float speed = length(velocity);
        vec3 direction = speed > 0.0 ? velocity / speed : vec3(0.0);
        radiance = vec4(pow((0.5 + 0.5 * direction) * min(speed / env.views.y, 1.0), vec3(2.2)), 1.0);
        transmittance = vec4(0.0);
    }
    if (view_mode == 3u) { radiance = vec4(hue(float(colour_index) / 7.0) * (colour_index == 7u ? 0.4 : 1.0), 1.0); transmittance = vec4(0.0); }
    if (view_mode == 4u) { radiance = vec4(kr * 4.0, 1.0); transmittance = vec4(0.0); }
    // Compositing passes (render --passes): the near side's data, linear and unscaled, or the
    // film's transmittance (over a background of one, the sides' product).
    if (view_mode == kPassThickness) { radiance = vec4(vec3(h), 1.0); transmittance = vec4(0.0); }
    if (view_mode == kPassNormal) { radiance = vec4(n, 1.0); transmittance = vec4(0.0); }
    if (view_mode == kPassDepth) { radiance = vec4(vec3(1.0 / gl_FragCoord.w), 1.0); transmittance = vec4(0.0); }
    if (view_mode == kPassTransmission) radiance = vec4(0.0, 0.0, 0.0, radiance.a);
    // A bursting film is gone where the front has passed (w < 0): the background shows through
    // untouched, and the edge covers the pixel by the front's distance over the pixel's
    // footprint (from the grid's gradient, as the table's level).
    if ((kFilmView & kBurstDrawn) != 0u) {
        float footprint = abs(ds_du.w) * duv.x + abs(ds_dv.w) * duv.y;
        float coverage = clamp(fluid.w / max(footprint, 1e-9) + 0.5, 0.0, 1.0);
        if (coverage <= 0.0) discard;
        radiance *= coverage;
        transmittance = mix(vec4(1.0), transmittance, coverage);
    }
}
