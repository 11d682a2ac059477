// The built-in procedural environment: sky, sun, a tiled ground and a ring of dark pillars at
// the horizon (something for the bubble to reflect). Radiance in linear sRGB. Its edges (tiles,
// pillars, the horizon) are box-filtered over the pixel's footprint from the derivatives of the
// direction, taken before any branch, so one look-up per pixel is anti-aliased in the sky and in
// the film's reflections alike (callers keep it in uniform control flow).
// Whole powers by squaring: CPU drivers evaluate pow() as exp2(y log2(x)), two transcendentals.
float power8(float x) { float x2 = x * x, x4 = x2 * x2; return x4 * x4; }
float power40(float x) { float x8 = power8(x), x16 = x8 * x8; return x16 * x16 * x8; }
float power64(float x) { return power8(power8(x)); }
float filteredEdge(float distance, float width) { return clamp(distance / max(width, 1e-6) + 0.5, 0.0, 1.0); }
vec3 environmentRadiance(vec3 d, vec3 sun, float sun_scale, bool ground) {
    d = normalize(d);
    vec3 zenith = vec3(0.35, 0.62, 1.6), horizon = vec3(1.9, 1.8, 1.65);
    vec3 sky = mix(horizon, zenith, pow(clamp(d.y, 0.0, 1.0), 0.45));
    float s = dot(d, sun);
    sky += sun_scale * (60.0 * smoothstep(0.99985, 0.99995, s) + 0.25 * power64(max(s, 0.0)));
    float azimuth = atan(d.z, d.x);
    vec2 p = d.xz / max(-d.y, 0.02) * 1.5;
    // Footprints: of the height, of the azimuth (from the direction's: d azimuth =
    // (x dz - z dx) / (x^2 + z^2), with no seam at +-pi and no second arc tangent), and of the
    // ground's tile coordinates.
    float wy = fwidth(d.y);
    vec3 dx = dFdx(d), dy = dFdy(d);
    float waz = 2.5 * min((abs(d.x * dx.z - d.z * dx.x) + abs(d.x * dy.z - d.z * dy.x)) / max(d.x * d.x + d.z * d.z, 1e-12), 1e3);
    vec2 wp = fwidth(p);
    float above = filteredEdge(d.y, wy);
    if (!ground) return mix(mix(horizon, horizon * 0.35, pow(min(max(-d.y, 0.0), 1.0), 0.6)), sky, above); // a hazy ground-less horizon
    // Pillars: between the horizon and their top, inside their share of the azimuth.
    float f = fract(azimuth * 2.5);
    float across = min(filteredEdge(f, waz) * filteredEdge(0.18 - f, waz) + filteredEdge(f - 1.0, waz), 1.0);
    float pillar = filteredEdge(0.18 + 0.06 * sin(azimuth * 3.0) - d.y, wy) * across;
    sky = mix(sky, vec3(0.03, 0.03, 0.035) + 0.2 * horizon * max(d.y, 0.0), pillar);
    // The ground's tiles, box-filtered (the integral of the checker over the footprint); they
    // shrink towards the horizon, where their contrast fades before the filter has to.
    vec2 q = 0.5 * wp + 1e-6;
    vec2 i = (abs(fract((p - q) * 0.5) - 0.5) - abs(fract((p + q) * 0.5) - 0.5)) / q;
    float checker = mix(0.5, 0.5 - 0.5 * i.x * i.y, smoothstep(0.03, 0.35, -d.y));
    vec3 floor_radiance = mix(mix(vec3(0.025, 0.025, 0.03), vec3(0.09, 0.08, 0.07), checker), horizon * 0.3, power40(clamp(1.0 + d.y, 0.0, 1.0)));
    return mix(floor_radiance, sky, above);
}

// The scene's environment: the cube map made from its image when it has one, else the sky
// above, turned about +y and scaled as the uniform says (the sun's disc in the procedural sky
// stays where the light is). Which of the two is a constant of the pipeline: a CPU driver runs
// both sides of a branch in every pixel, so only the one taken is compiled.
layout(constant_id = 0) const bool kEnvironmentMapped = false;
layout(set = 0, binding = 4) uniform samplerCube environment_map;
layout(set = 0, binding = 5) uniform Environment { EnvironmentUniform env; };
vec3 turnEnvironment(vec3 d) { return vec3(env.turn.x * d.x - env.turn.y * d.z, d.y, env.turn.y * d.x + env.turn.x * d.z); }
vec3 sceneEnvironment(vec3 d, vec3 sun, float sun_scale) {
    vec3 e = turnEnvironment(d);
    vec3 radiance;
    if (kEnvironmentMapped)
        radiance = texture(environment_map, e).rgb; // at the level its footprint asks
    else
        radiance = environmentRadiance(e, turnEnvironment(sun), sun_scale, (env.flags & kNoGround) == 0u);
    return radiance * env.turn.z;
}
