#version 410 core
// Views of the baked AO: 0 colour x A, 1 A alone, 2 Lambert + ambient x A, 3 another effect's
// look x A, 4 the CPU reference's A, 5 |A - reference| as a heat map.
#include "lighting.glsl"
#include "color.glsl"

in vec3 v_normal;
in float v_ao;
in float v_ao_ref;

uniform int u_view_mode;
uniform vec3 u_base_color;
uniform float u_strength;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform sampler2D t_base;

out vec4 f_color;

vec3 heat(float e) {  // 0 black, 0.05 red, 0.1 and more yellow
    float t = clamp(e / 0.1, 0.0, 1.0);
    return vec3(min(1.0, 2.0 * t), max(0.0, 2.0 * t - 1.0), 0.0);
}

void main() {
    float a = pow(clamp(v_ao, 0.0, 1.0), u_strength);
    vec3 c;
    if (u_view_mode == 0) {
        c = u_base_color * a;
    } else if (u_view_mode == 1) {
        c = srgb_to_linear(vec3(a));  // the AO term as the pixel's value (A = 0.5: mid grey)
    } else if (u_view_mode == 2) {
        vec3 n = normalize(v_normal);
        float d = max(dot(n, normalize(u_light_dir)), 0.0);
        c = u_base_color * a * (0.35 + 0.65 * d) * u_light_color;
    } else if (u_view_mode == 3) {
        c = texelFetch(t_base, ivec2(gl_FragCoord.xy), 0).rgb * a;
    } else if (u_view_mode == 4) {
        c = srgb_to_linear(vec3(pow(clamp(v_ao_ref, 0.0, 1.0), u_strength)));
    } else {
        c = heat(abs(v_ao - v_ao_ref));
    }
    f_color = vec4(c, 1.0);
}
