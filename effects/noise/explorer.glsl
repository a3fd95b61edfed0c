#ifndef SP_NOISE_EXPLORER_GLSL
#define SP_NOISE_EXPLORER_GLSL
// The noise explorer's sampling: the library's noise of a chosen type and dimension, summed
// over octaves exactly like fbm.glsl (same operations and shifts, so fbm() and app/noise_ref.py
// agree), with each octave's contribution available separately for the octave plots.
//
// A view coordinate q = (x, y, z) in object units and the time offset t map to the noise point
//   1D: x f + t      2D: (x f + t, y f)      3D: (x f, y f, z f + t)      4D: (x f, y f, z f, t)
#include "fbm.glsl"

// The noise type is a compile-time variant too, SP_NOISE_TYPE (fbm.glsl: 0 value, 1 gradient
// cubic, 2 gradient quintic, 3 simplex); without it, the uniform u_noise_type picks the type.
#ifndef SP_NOISE_TYPE
uniform int u_noise_type;
#define EXPLORER_TYPE u_noise_type
#else
#define EXPLORER_TYPE SP_NOISE_TYPE
#endif
// The dimension (1..4) is a compile-time variant, EXPLORER_DIM (effect.py builds one program per
// dimension): as a uniform, every program held all four dimensions' noise functions, and
// llvmpipe JIT-compiled (and ran) them all.
#ifndef EXPLORER_DIM
uniform int u_dimension;       // 1..4
#define EXPLORER_DIM u_dimension
#endif
uniform float u_frequency;     // lattice cells per object unit
uniform int u_octaves;
uniform float u_persistence;   // gain
uniform float u_lacunarity;
uniform float u_time_offset;
uniform float u_speed;
uniform float u_time;

// one octave of the selected noise (1D simplex is the 2D simplex along y = 0)
float explorer_base(vec4 p) {
    if (EXPLORER_DIM <= 1) {
        if (EXPLORER_TYPE == 0) return value_noise(p.x);
        if (EXPLORER_TYPE == 3) return simplex_noise(vec2(p.x, 0.0));
        return gradient_noise(p.x, EXPLORER_TYPE - 1);
    }
    if (EXPLORER_DIM == 2) return noise_by_type(p.xy, EXPLORER_TYPE);
    if (EXPLORER_DIM == 3) return noise_by_type(p.xyz, EXPLORER_TYPE);
    return noise_by_type(p, EXPLORER_TYPE);
}

vec4 explorer_point(vec3 q) {
    float t = u_time_offset + u_speed * u_time;
    if (EXPLORER_DIM <= 1) return vec4(q.x * u_frequency + t, 0.0, 0.0, 0.0);
    if (EXPLORER_DIM == 2) return vec4(q.x * u_frequency + t, q.y * u_frequency, 0.0, 0.0);
    if (EXPLORER_DIM == 3) return vec4(q * u_frequency + vec3(0.0, 0.0, t), 0.0);
    return vec4(q * u_frequency, t);
}

// the fbm shift restricted to the used components (fbm.glsl's SP_FBM_SHIFT)
vec4 explorer_shift() {
    vec4 s = SP_FBM_SHIFT;
    if (EXPLORER_DIM <= 1) return vec4(s.x, 0.0, 0.0, 0.0);
    if (EXPLORER_DIM == 2) return vec4(s.xy, 0.0, 0.0);
    if (EXPLORER_DIM == 3) return vec4(s.xyz, 0.0);
    return s;
}

// sum_k gain^k noise(p_k) / sum_k gain^k (fbm), and the raw noise of octave `solo` (1-based)
// in *solo_value; octave k's share of the sum is gain^k noise_k / norm.
float explorer_fbm(vec3 q, int solo, out float solo_value) {
    vec4 p = explorer_point(q);
    vec4 shift = explorer_shift();
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    solo_value = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= u_octaves) break;
        float n = explorer_base(p);
        if (k + 1 == solo) solo_value = n;
        sum += amp * n;
        norm += amp;
        amp *= u_persistence;
        p = p * u_lacunarity + shift;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

// the amplitude normaliser sum_k gain^k of the active octaves
float explorer_norm() {
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= u_octaves) break;
        norm += amp;
        amp *= u_persistence;
    }
    return norm;
}

// what the slice and solid views show: the fbm sum, or one octave alone (u_solo_octave >= 1)
uniform int u_solo_octave;
float explorer_value(vec3 q) {
    float solo;
    float s = explorer_fbm(q, u_solo_octave, solo);
    return u_solo_octave >= 1 && u_solo_octave <= u_octaves ? solo : s;
}

#endif
