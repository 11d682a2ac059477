// The built-in procedural environment: sky, sun, a tiled ground and a ring of dark pillars at
// the horizon (something for the bubble to reflect). Radiance in linear sRGB.
vec3 environmentRadiance(vec3 d, vec3 sun, float sun_scale, bool ground) {
    d = normalize(d);
    vec3 zenith = vec3(0.35, 0.62, 1.6), horizon = vec3(1.9, 1.8, 1.65);
    vec3 sky = mix(horizon, zenith, pow(clamp(d.y, 0.0, 1.0), 0.45));
    float s = dot(d, sun);
    sky += sun_scale * (60.0 * smoothstep(0.99985, 0.99995, s) + 0.25 * pow(max(s, 0.0), 64.0));
    float azimuth = atan(d.z, d.x);
    if (!ground) return d.y >= 0.0 ? sky : mix(horizon, horizon * 0.35, pow(min(-d.y, 1.0), 0.6)); // a hazy ground-less horizon
    if (d.y > 0.0 && d.y < 0.18 + 0.06 * sin(azimuth * 3.0) && fract(azimuth * 2.5) < 0.18)
        sky = vec3(0.03, 0.03, 0.035) + 0.2 * horizon * d.y;
    if (d.y < 0.0) {
        vec2 p = d.xz / max(-d.y, 0.02) * 1.5;
        // Tiles shrink towards the horizon: fade their contrast out before they alias.
        float checker = mix(0.5, mod(floor(p.x) + floor(p.y), 2.0), smoothstep(0.03, 0.35, -d.y));
        vec3 ground = mix(vec3(0.025, 0.025, 0.03), vec3(0.09, 0.08, 0.07), checker);
        sky = mix(ground, horizon * 0.3, pow(1.0 + d.y, 40.0));
    }
    return sky;
}

// The scene's environment: the cube map made from its image when it has one, else the sky
// above, turned about +y and scaled as the uniform says (the sun's disc in the procedural sky
// stays where the light is).
layout(set = 0, binding = 4) uniform samplerCube environment_map;
layout(set = 0, binding = 5) uniform Environment { EnvironmentUniform env; };
vec3 turnEnvironment(vec3 d) { return vec3(env.turn.x * d.x - env.turn.y * d.z, d.y, env.turn.y * d.x + env.turn.x * d.z); }
vec3 sceneEnvironment(vec3 d, vec3 sun, float sun_scale) {
    vec3 e = turnEnvironment(d);
    vec3 radiance = (env.flags & kEnvironmentMap) != 0u ? textureLod(environment_map, e, 0.0).rgb
                                                       : environmentRadiance(e, turnEnvironment(sun), sun_scale, (env.flags & kNoGround) == 0u);
    return radiance * env.turn.z;
}
