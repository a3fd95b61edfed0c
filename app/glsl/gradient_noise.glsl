// gradient_noise.glsl - Perlin-style gradient noise 1D-4D (shaderplay shared library).
//
//   float gradient_noise(float|vec2|vec3|vec4 p, int blend)   blend 0: cubic 3t^2-2t^3 (C1)
//                                                              blend 1: quintic 6t^5-15t^4+10t^3 (C2)
//   float gradient_noise(float|vec2|vec3|vec4 p)              quintic
//   float gradient_noise_cubic(...)  float gradient_noise_quintic(...)   float perlin_noise(...) (quintic)
//
// Unit gradients from the hash (1D: slope in [-1,1); 2D: uniform angle; 3D/4D: normalised
// hashed point of the cube). Exactly 0 at every integer lattice point. With unit gradients the
// extreme value is sqrt(D)/2 at a cell centre, so the result is scaled by 2/sqrt(D): |n| <= 1.
#ifndef SP_GRADIENT_NOISE_GLSL
#define SP_GRADIENT_NOISE_GLSL

#include "hash.glsl"

float sp_fade(float t, int blend) {
    return blend == 0 ? t * t * (3.0 - 2.0 * t) : t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}
vec2 sp_fade(vec2 t, int blend) {
    return blend == 0 ? t * t * (3.0 - 2.0 * t) : t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}
vec3 sp_fade(vec3 t, int blend) {
    return blend == 0 ? t * t * (3.0 - 2.0 * t) : t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}
vec4 sp_fade(vec4 t, int blend) {
    return blend == 0 ? t * t * (3.0 - 2.0 * t) : t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// unit gradients from hash words
vec2 sp_grad2(uint h) {
    float a = hash_to_float(h) * 6.28318530718;
    return vec2(cos(a), sin(a));
}
vec3 sp_grad3(uvec3 h) {
    vec3 v = hash_to_snorm(h);
    return v * (1.0 / sqrt(max(dot(v, v), 1e-30)));
}
vec4 sp_grad4(uvec4 h) {
    vec4 v = hash_to_snorm(h);
    return v * (1.0 / sqrt(max(dot(v, v), 1e-30)));
}

float gradient_noise(float p, int blend) {
    float i = floor(p);
    float f = p - i;
    int c = int(i);
    float g0 = hash_to_snorm(hash_lattice(c).x);
    float g1 = hash_to_snorm(hash_lattice(c + 1).x);
    return mix(g0 * f, g1 * (f - 1.0), sp_fade(f, blend)) * 2.0;
}

float gradient_noise(vec2 p, int blend) {
    vec2 i = floor(p);
    vec2 f = p - i;
    ivec2 c = ivec2(i);
    float n00 = dot(sp_grad2(hash_lattice(c).x), f);
    float n10 = dot(sp_grad2(hash_lattice(c + ivec2(1, 0)).x), f - vec2(1.0, 0.0));
    float n01 = dot(sp_grad2(hash_lattice(c + ivec2(0, 1)).x), f - vec2(0.0, 1.0));
    float n11 = dot(sp_grad2(hash_lattice(c + ivec2(1, 1)).x), f - vec2(1.0, 1.0));
    vec2 u = sp_fade(f, blend);
    return mix(mix(n00, n10, u.x), mix(n01, n11, u.x), u.y) * 1.41421356;
}

float sp_corner3(ivec3 c, vec3 f, ivec3 o) {
    return dot(sp_grad3(hash_lattice(c + o)), f - vec3(o));
}

float gradient_noise(vec3 p, int blend) {
    vec3 i = floor(p);
    vec3 f = p - i;
    ivec3 c = ivec3(i);
    vec3 u = sp_fade(f, blend);
    float n000 = sp_corner3(c, f, ivec3(0, 0, 0));
    float n100 = sp_corner3(c, f, ivec3(1, 0, 0));
    float n010 = sp_corner3(c, f, ivec3(0, 1, 0));
    float n110 = sp_corner3(c, f, ivec3(1, 1, 0));
    float n001 = sp_corner3(c, f, ivec3(0, 0, 1));
    float n101 = sp_corner3(c, f, ivec3(1, 0, 1));
    float n011 = sp_corner3(c, f, ivec3(0, 1, 1));
    float n111 = sp_corner3(c, f, ivec3(1, 1, 1));
    float y0 = mix(mix(n000, n100, u.x), mix(n010, n110, u.x), u.y);
    float y1 = mix(mix(n001, n101, u.x), mix(n011, n111, u.x), u.y);
    return mix(y0, y1, u.z) * 1.15470054;
}

float gradient_noise(vec4 p, int blend) {
    vec4 i = floor(p);
    vec4 f = p - i;
    ivec4 c = ivec4(i);
    vec4 u = sp_fade(f, blend);
    float n[16];
    for (int k = 0; k < 16; ++k) {
        ivec4 o = ivec4(k & 1, (k >> 1) & 1, (k >> 2) & 1, (k >> 3) & 1);
        n[k] = dot(sp_grad4(hash_lattice(c + o)), f - vec4(o));
    }
    for (int k = 0; k < 8; ++k) n[k] = mix(n[2 * k], n[2 * k + 1], u.x);
    for (int k = 0; k < 4; ++k) n[k] = mix(n[2 * k], n[2 * k + 1], u.y);
    for (int k = 0; k < 2; ++k) n[k] = mix(n[2 * k], n[2 * k + 1], u.z);
    return mix(n[0], n[1], u.w);
}

float gradient_noise(float p) { return gradient_noise(p, 1); }
float gradient_noise(vec2 p) { return gradient_noise(p, 1); }
float gradient_noise(vec3 p) { return gradient_noise(p, 1); }
float gradient_noise(vec4 p) { return gradient_noise(p, 1); }
float gradient_noise_cubic(float p) { return gradient_noise(p, 0); }
float gradient_noise_cubic(vec2 p) { return gradient_noise(p, 0); }
float gradient_noise_cubic(vec3 p) { return gradient_noise(p, 0); }
float gradient_noise_cubic(vec4 p) { return gradient_noise(p, 0); }
float gradient_noise_quintic(float p) { return gradient_noise(p, 1); }
float gradient_noise_quintic(vec2 p) { return gradient_noise(p, 1); }
float gradient_noise_quintic(vec3 p) { return gradient_noise(p, 1); }
float gradient_noise_quintic(vec4 p) { return gradient_noise(p, 1); }
float perlin_noise(float p) { return gradient_noise(p, 1); }
float perlin_noise(vec2 p) { return gradient_noise(p, 1); }
float perlin_noise(vec3 p) { return gradient_noise(p, 1); }
float perlin_noise(vec4 p) { return gradient_noise(p, 1); }

#endif // SP_GRADIENT_NOISE_GLSL
