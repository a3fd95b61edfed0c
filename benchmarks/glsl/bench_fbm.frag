#version 410 core
// OCTAVES-octave fBm of noise3(vec3) over the viewport; noise3 comes from the file under test
// (bench_noise.py makes "noise3_impl.glsl" include it).
#include "noise3_impl.glsl"

uniform vec2 u_res;
out vec4 frag;

void main() {
    vec3 p = vec3(gl_FragCoord.xy / u_res * 8.0, 0.37);
    float sum = 0.0;
    float amp = 0.5;
    for (int k = 0; k < OCTAVES; ++k) {
        sum += amp * noise3(p);
        p = p * 2.0 + vec3(19.19, 7.31, 13.73);
        amp *= 0.5;
    }
    frag = vec4(vec3(sum * 0.5 + 0.5), 1.0);
}
