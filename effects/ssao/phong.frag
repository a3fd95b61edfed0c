#version 410 core
// Plain Phong (no AO): the benchmark's baseline and the "phong" view.
#include "lighting.glsl"
in vec3 v_world;
in vec3 v_normal;
uniform vec3 u_base_color;
uniform vec3 u_light_dir;
uniform vec3 u_eye_world;
uniform float u_ambient_level;
out vec4 f_color;
void main() {
    vec3 n = normalize(v_normal);
    vec3 v = normalize(u_eye_world - v_world);
    if (dot(n, v) < 0.0) n = -n;
    vec3 l = normalize(u_light_dir);
    float d = max(dot(n, l), 0.0);
    vec3 c = u_base_color * (u_ambient_level + (1.0 - u_ambient_level) * d)
             + 0.15 * phong_specular(n, l, v, 32.0);
    f_color = vec4(c, 1.0);
}
