#ifndef SP_PROJECTION_GLSL
#define SP_PROJECTION_GLSL
// Texture lookups for meshes without UVs.

// Triplanar mapping: three planar projections of the object-space position blended by the
// object-space normal (sharpness 4). Tiles once per `scale` object units.
vec4 triplanar(sampler2D tex, vec3 p, vec3 n, float scale) {
    vec3 w = pow(abs(normalize(n)), vec3(4.0));
    w /= (w.x + w.y + w.z);
    vec2 s = p.zy / scale, t = p.xz / scale, u = p.xy / scale;
    return texture(tex, s) * w.x + texture(tex, t) * w.y + texture(tex, u) * w.z;
}

#endif
