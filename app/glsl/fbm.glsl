// fbm.glsl - fractal sums of the noise library (shaderplay shared library).
//
//   float noise_by_type(vec2|vec3|vec4 p, int type)     type 0 value, 1 gradient (cubic blend),
//                                                       2 gradient (quintic), 3 simplex
//   float fbm(vec2|vec3|vec4 p, int type, int octaves, float gain, float lacunarity)
//   float fbm(vec2|vec3|vec4 p, int type, int octaves)            gain 0.5, lacunarity 2
//   float turbulence(vec2|vec3|vec4 p, int type, int octaves, float gain, float lacunarity)
//   float turbulence(vec2|vec3|vec4 p, int type, int octaves)
//
// fbm = sum_k gain^k noise(p_k) / sum_k gain^k with p_0 = p, p_{k+1} = lacunarity*p_k + shift:
// normalised by the amplitude sum, so |fbm| <= 1 and turbulence (sum of |noise|) is in [0, 1].
// The constant shift keeps the octaves' lattice zeros from lining up at the origin.
// octaves is clamped to [0, SP_FBM_MAX_OCTAVES] (10); 0 octaves gives 0.
#ifndef SP_FBM_GLSL
#define SP_FBM_GLSL

#include "value_noise.glsl"
#include "gradient_noise.glsl"
#include "simplex_noise.glsl"

#define SP_FBM_MAX_OCTAVES 10

// SP_NOISE_TYPE (0..3), when defined, fixes the type of every noise_by_type/fbm/turbulence call
// at compile time (their type argument is ignored): an effect that builds one program per noise
// type compiles one noise function instead of all of them (llvmpipe JIT-compiles and runs every
// branch of a runtime type switch: ~2.5x the code of one type).
#ifdef SP_NOISE_TYPE
#define SP_TYPE(t) SP_NOISE_TYPE
#else
#define SP_TYPE(t) (t)
#endif
#define SP_FBM_SHIFT vec4(19.19, 7.31, 13.73, 3.17)

float noise_by_type(vec2 p, int type) {
    if (SP_TYPE(type) == 0) return value_noise(p);
    if (SP_TYPE(type) == 1) return gradient_noise(p, 0);
    if (SP_TYPE(type) == 2) return gradient_noise(p, 1);
    return simplex_noise(p);
}
float noise_by_type(vec3 p, int type) {
    if (SP_TYPE(type) == 0) return value_noise(p);
    if (SP_TYPE(type) == 1) return gradient_noise(p, 0);
    if (SP_TYPE(type) == 2) return gradient_noise(p, 1);
    return simplex_noise(p);
}
float noise_by_type(vec4 p, int type) {
    if (SP_TYPE(type) == 0) return value_noise(p);
    if (SP_TYPE(type) == 1) return gradient_noise(p, 0);
    if (SP_TYPE(type) == 2) return gradient_noise(p, 1);
    return simplex_noise(p);
}

float fbm(vec2 p, int type, int octaves, float gain, float lacunarity) {
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= octaves) break;
        sum += amp * noise_by_type(p, type);
        norm += amp;
        amp *= gain;
        p = p * lacunarity + SP_FBM_SHIFT.xy;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

float fbm(vec3 p, int type, int octaves, float gain, float lacunarity) {
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= octaves) break;
        sum += amp * noise_by_type(p, type);
        norm += amp;
        amp *= gain;
        p = p * lacunarity + SP_FBM_SHIFT.xyz;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

float fbm(vec4 p, int type, int octaves, float gain, float lacunarity) {
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= octaves) break;
        sum += amp * noise_by_type(p, type);
        norm += amp;
        amp *= gain;
        p = p * lacunarity + SP_FBM_SHIFT;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

float turbulence(vec2 p, int type, int octaves, float gain, float lacunarity) {
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= octaves) break;
        sum += amp * abs(noise_by_type(p, type));
        norm += amp;
        amp *= gain;
        p = p * lacunarity + SP_FBM_SHIFT.xy;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

float turbulence(vec3 p, int type, int octaves, float gain, float lacunarity) {
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= octaves) break;
        sum += amp * abs(noise_by_type(p, type));
        norm += amp;
        amp *= gain;
        p = p * lacunarity + SP_FBM_SHIFT.xyz;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

float turbulence(vec4 p, int type, int octaves, float gain, float lacunarity) {
    float sum = 0.0;
    float amp = 1.0;
    float norm = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= octaves) break;
        sum += amp * abs(noise_by_type(p, type));
        norm += amp;
        amp *= gain;
        p = p * lacunarity + SP_FBM_SHIFT;
    }
    return norm > 0.0 ? sum / norm : 0.0;
}

float fbm(vec2 p, int type, int octaves) { return fbm(p, type, octaves, 0.5, 2.0); }
float fbm(vec3 p, int type, int octaves) { return fbm(p, type, octaves, 0.5, 2.0); }
float fbm(vec4 p, int type, int octaves) { return fbm(p, type, octaves, 0.5, 2.0); }
float turbulence(vec2 p, int type, int octaves) { return turbulence(p, type, octaves, 0.5, 2.0); }
float turbulence(vec3 p, int type, int octaves) { return turbulence(p, type, octaves, 0.5, 2.0); }
float turbulence(vec4 p, int type, int octaves) { return turbulence(p, type, octaves, 0.5, 2.0); }

#endif // SP_FBM_GLSL
