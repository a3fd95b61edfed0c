#version 410 core
// One library function per compile, called with uniform arguments so nothing folds away
// (bench_shader_jit.py: JIT cost per function). PROBE picks the call.
#include "fbm.glsl"

uniform int u_type;
uniform int u_octaves;
uniform vec2 u_res;
out vec4 frag;

void main() {
    vec4 p = vec4(gl_FragCoord.xy / u_res * 8.0, 0.37, 0.11);
    float v = 0.0;
#if PROBE == 0
    v = 0.5;
#elif PROBE == 1
    v = value_noise(p.xy);
#elif PROBE == 2
    v = value_noise(p.xyz);
#elif PROBE == 3
    v = value_noise(p);
#elif PROBE == 4
    v = gradient_noise(p.xy, 1);
#elif PROBE == 5
    v = gradient_noise(p.xyz, 1);
#elif PROBE == 6
    v = gradient_noise(p, 1);
#elif PROBE == 7
    v = simplex_noise(p.xy);
#elif PROBE == 8
    v = simplex_noise(p.xyz);
#elif PROBE == 9
    v = simplex_noise(p);
#elif PROBE == 10
    v = noise_by_type(p.xyz, u_type);
#elif PROBE == 11
    v = fbm(p.xyz, u_type, u_octaves);
#elif PROBE == 12
    v = fbm(p.xyz, 2, 4);
#elif PROBE == 13
    v = turbulence(p.xyz, u_type, u_octaves);
#elif PROBE == 14
    v = fbm(p, u_type, u_octaves);
#endif
    frag = vec4(vec3(v * 0.5 + 0.5), 1.0);
}
