// value_noise.glsl - value noise 1D-4D (shaderplay shared library).
//
//   float value_noise(float|vec2|vec3|vec4 p)      in [-1, 1], mean 0
//
// Each lattice point gets a hashed value in [-1,1); the noise is the Catmull-Rom (cubic,
// interpolating, C1) spline through the 4 lattice values around p on each axis (tensor product:
// 4/16/64/256 hashes for 1/2/3/4D). Linear or smoothstep-weighted interpolation of 2 values
// leaves visible grid artefacts (derivative zero at every lattice point); Catmull-Rom does not.
// Catmull-Rom overshoots: its weights' absolute sum peaks at 1.25 (t = 0.5), so the result is
// scaled by 1.25^-D, a hard bound of 1 (std ~0.42/0.30/0.22/0.16 for 1/2/3/4D).
// Value noise is NOT zero at lattice points (it equals the scaled lattice value there).
#ifndef SP_VALUE_NOISE_GLSL
#define SP_VALUE_NOISE_GLSL

#include "hash.glsl"

vec4 sp_catmull_rom_weights(float t) {
    float t2 = t * t;
    float t3 = t2 * t;
    return vec4(0.5 * (-t3 + 2.0 * t2 - t), 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                0.5 * (-3.0 * t3 + 4.0 * t2 + t), 0.5 * (t3 - t2));
}

float sp_lattice_value(int c) { return hash_to_snorm(hash_lattice(c).x); }
float sp_lattice_value(ivec2 c) { return hash_to_snorm(hash_lattice(c).x); }
float sp_lattice_value(ivec3 c) { return hash_to_snorm(hash_lattice(c).x); }
float sp_lattice_value(ivec4 c) { return hash_to_snorm(hash_lattice(c).x); }

float value_noise(float p) {
    float i = floor(p);
    float f = p - i;
    int c = int(i);
    vec4 w = sp_catmull_rom_weights(f);
    float n = w.x * sp_lattice_value(c - 1);
    n += w.y * sp_lattice_value(c);
    n += w.z * sp_lattice_value(c + 1);
    n += w.w * sp_lattice_value(c + 2);
    return n * 0.8;
}

// dot(w, values of the 4 cells c + (-1..2, 0, ...)) in x order
float sp_value_row(ivec2 c, vec4 w) {
    float n = w.x * sp_lattice_value(c + ivec2(-1, 0));
    n += w.y * sp_lattice_value(c);
    n += w.z * sp_lattice_value(c + ivec2(1, 0));
    n += w.w * sp_lattice_value(c + ivec2(2, 0));
    return n;
}
float sp_value_row(ivec3 c, vec4 w) {
    float n = w.x * sp_lattice_value(c + ivec3(-1, 0, 0));
    n += w.y * sp_lattice_value(c);
    n += w.z * sp_lattice_value(c + ivec3(1, 0, 0));
    n += w.w * sp_lattice_value(c + ivec3(2, 0, 0));
    return n;
}
float sp_value_row(ivec4 c, vec4 w) {
    float n = w.x * sp_lattice_value(c + ivec4(-1, 0, 0, 0));
    n += w.y * sp_lattice_value(c);
    n += w.z * sp_lattice_value(c + ivec4(1, 0, 0, 0));
    n += w.w * sp_lattice_value(c + ivec4(2, 0, 0, 0));
    return n;
}

float value_noise(vec2 p) {
    vec2 i = floor(p);
    vec2 f = p - i;
    ivec2 c = ivec2(i);
    vec4 wx = sp_catmull_rom_weights(f.x);
    vec4 wy = sp_catmull_rom_weights(f.y);
    float n = 0.0;
    for (int y = 0; y < 4; ++y) {
        n += wy[y] * sp_value_row(c + ivec2(0, y - 1), wx);
    }
    return n * 0.64;
}

float value_noise(vec3 p) {
    vec3 i = floor(p);
    vec3 f = p - i;
    ivec3 c = ivec3(i);
    vec4 wx = sp_catmull_rom_weights(f.x);
    vec4 wy = sp_catmull_rom_weights(f.y);
    vec4 wz = sp_catmull_rom_weights(f.z);
    float n = 0.0;
    for (int z = 0; z < 4; ++z) {
        float nz = 0.0;
        for (int y = 0; y < 4; ++y) {
            nz += wy[y] * sp_value_row(c + ivec3(0, y - 1, z - 1), wx);
        }
        n += wz[z] * nz;
    }
    return n * 0.512;
}

float value_noise(vec4 p) {
    vec4 i = floor(p);
    vec4 f = p - i;
    ivec4 c = ivec4(i);
    vec4 wx = sp_catmull_rom_weights(f.x);
    vec4 wy = sp_catmull_rom_weights(f.y);
    vec4 wz = sp_catmull_rom_weights(f.z);
    vec4 ww = sp_catmull_rom_weights(f.w);
    float n = 0.0;
    for (int w = 0; w < 4; ++w) {
        float nw = 0.0;
        for (int z = 0; z < 4; ++z) {
            float nz = 0.0;
            for (int y = 0; y < 4; ++y) {
                nz += wy[y] * sp_value_row(c + ivec4(0, y - 1, z - 1, w - 1), wx);
            }
            nw += wz[z] * nz;
        }
        n += ww[w] * nw;
    }
    return n * 0.4096;
}

#endif // SP_VALUE_NOISE_GLSL
