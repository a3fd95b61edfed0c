#version 410 core
// The lecture's brick: lighting per vertex, the object-space x/y position passed on.
#include "lighting.glsl"

in vec3 in_position;
in vec3 in_normal;

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform float u_ambient;
uniform float u_specular;   // SpecularContribution of the Orange Book
uniform int u_lighting;     // 0 = lit per vertex, 1 = unlit (flat, for measuring the pattern)

out vec2 v_mc_position;
out float v_light_intensity;

void main() {
    vec3 world = (u_model * vec4(in_position, 1.0)).xyz;
    vec3 n = normalize(u_normal_matrix * in_normal);
    vec3 l = normalize(u_light_dir);
    vec3 v = normalize(u_eye_world - world);
    float diffuse = max(dot(n, l), 0.0);
    float spec = phong_specular(n, l, v, 16.0);
    float lit = (1.0 - u_specular) * diffuse + u_specular * spec;
    v_light_intensity = u_lighting == 1 ? 1.0 : u_ambient + (1.0 - u_ambient) * lit;
    v_mc_position = in_position.xy;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
