#version 410 core
// The library's own fbm(vec3, NOISE_TYPE, OCTAVES, 0.5, 2.0) (runtime type dispatch included).
#include "fbm.glsl"

uniform vec2 u_res;
out vec4 frag;

void main() {
    vec3 p = vec3(gl_FragCoord.xy / u_res * 8.0, 0.37);
    frag = vec4(vec3(fbm(p, NOISE_TYPE, OCTAVES, 0.5, 2.0) * 0.5 + 0.5), 1.0);
}
