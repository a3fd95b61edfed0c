#version 410 core
// Evaluates one noise-library function per fragment at the point stored in u_points.
// u_func codes are listed in tests/glsl_harness.py (FUNCS).
#include "fbm.glsl"

uniform sampler2D u_points;
uniform int u_func;
uniform int u_type;
uniform int u_octaves;
uniform float u_gain;
uniform float u_lacunarity;
out vec4 frag;

void main() {
    vec4 q = texelFetch(u_points, ivec2(gl_FragCoord.xy), 0);
    vec4 r = vec4(0.0);
    switch (u_func) {
    case 1: r.x = value_noise(q.x); break;
    case 2: r.x = value_noise(q.xy); break;
    case 3: r.x = value_noise(q.xyz); break;
    case 4: r.x = value_noise(q); break;
    case 11: r.x = gradient_noise(q.x, u_type); break;
    case 12: r.x = gradient_noise(q.xy, u_type); break;
    case 13: r.x = gradient_noise(q.xyz, u_type); break;
    case 14: r.x = gradient_noise(q, u_type); break;
    case 22: r.x = simplex_noise(q.xy); break;
    case 23: r.x = simplex_noise(q.xyz); break;
    case 24: r.x = simplex_noise(q); break;
    case 32: r.xyz = simplex_noise_grad(q.xy); break;
    case 33: r = simplex_noise_grad(q.xyz); break;
    case 42: r.x = fbm(q.xy, u_type, u_octaves, u_gain, u_lacunarity); break;
    case 43: r.x = fbm(q.xyz, u_type, u_octaves, u_gain, u_lacunarity); break;
    case 44: r.x = fbm(q, u_type, u_octaves, u_gain, u_lacunarity); break;
    case 52: r.x = turbulence(q.xy, u_type, u_octaves, u_gain, u_lacunarity); break;
    case 53: r.x = turbulence(q.xyz, u_type, u_octaves, u_gain, u_lacunarity); break;
    case 54: r.x = turbulence(q, u_type, u_octaves, u_gain, u_lacunarity); break;
    case 62: r.x = noise_by_type(q.xy, u_type); break;
    case 63: r.x = noise_by_type(q.xyz, u_type); break;
    case 64: r.x = noise_by_type(q, u_type); break;
    default: r = vec4(-99.0);
    }
    frag = r;
}
