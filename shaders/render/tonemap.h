// Exposure and a filmic curve (Narkowicz's fit of ACES) from the HDR target's radiance to
// display values, for tonemap.frag and tonemap_samples.frag. Over a transparent background the
// target holds premultiplied radiance: the curve maps the colour itself, and the output keeps
// straight alpha (as PNG stores it).
vec4 toneMapped(vec4 premultiplied, TonemapPush pc) {
    float alpha = clamp(premultiplied.a, 0.0, 1.0);
    vec3 x = (alpha > 0.0 ? premultiplied.rgb / alpha : vec3(0.0)) * pc.exposure;
    vec3 mapped = pc.mode == 0u ? clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0)
                                : clamp(x, 0.0, 1.0);
    return vec4(mapped, alpha);
}
