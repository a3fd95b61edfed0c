#version 410 core
// The SSAO views. 0 lit (Phong with the AO factor on the ambient term), 1 AO term, 2 AO before
// the blur, 3 position, 4 normal, 5 depth, 6 ray-traced truth, 7 SSAO | truth | error side by
// side, 8 error heat map |SSAO - truth| (black 0, red 0.1, yellow 0.2+).
#include "lighting.glsl"
#include "color.glsl"

uniform sampler2D t_pos;
uniform sampler2D t_normal;
uniform sampler2D t_ao;        // blurred
uniform sampler2D t_ao_raw;
uniform sampler2D t_truth;     // ray-traced A at reduced resolution (r), coverage (g)
uniform int u_view_mode;
uniform vec3 u_base_color;
uniform vec3 u_light_dir;      // world space
uniform mat4 u_view;
uniform float u_ambient_level;
uniform vec3 u_background;
uniform float u_far_shown;

in vec2 v_uv;
out vec4 f_color;

vec3 heat(float e) {
    float t = clamp(e / 0.2, 0.0, 1.0);
    return vec3(min(1.0, 2.0 * t), max(0.0, 2.0 * t - 1.0), 0.0);
}

vec3 grey(float a) { return srgb_to_linear(vec3(clamp(a, 0.0, 1.0))); }

vec3 shade(vec2 uv, int mode) {
    vec4 g = texture(t_pos, uv);
    if (g.w < 0.5) return u_background;
    vec3 n = normalize(texture(t_normal, uv).xyz);
    float a = texture(t_ao, uv).r;
    if (mode == 0) {
        vec3 l = normalize(mat3(u_view) * u_light_dir);
        vec3 v = normalize(-g.xyz);
        float d = max(dot(n, l), 0.0);
        return u_base_color * (u_ambient_level * a + (1.0 - u_ambient_level) * d)
               + 0.15 * phong_specular(n, l, v, 32.0);
    }
    if (mode == 1) return grey(a);
    if (mode == 2) return grey(texture(t_ao_raw, uv).r);
    if (mode == 3) return clamp(g.xyz * 0.5 + 0.5, 0.0, 1.0);
    if (mode == 4) return n * 0.5 + 0.5;
    if (mode == 5) return vec3(clamp(-g.z / u_far_shown, 0.0, 1.0));
    vec2 tr = texture(t_truth, uv).rg;
    float truth = tr.g > 0.0 ? tr.r / tr.g : 1.0;
    if (mode == 6) return grey(truth);
    return heat(abs(a - truth));
}

void main() {
    if (u_view_mode == 7) {
        // three panels, each the frame at half size (its middle two thirds across):
        // SSAO's AO term, the truth, the error
        int i = int(floor(v_uv.x * 3.0));
        vec2 uv = vec2(0.5 + (fract(v_uv.x * 3.0) - 0.5) * (2.0 / 3.0), (v_uv.y - 0.25) * 2.0);
        if (uv.y < 0.0 || uv.y > 1.0) { f_color = vec4(u_background, 1.0); return; }
        f_color = vec4(shade(uv, i == 0 ? 1 : (i == 1 ? 6 : 8)), 1.0);
        return;
    }
    f_color = vec4(shade(v_uv, u_view_mode), 1.0);
}
