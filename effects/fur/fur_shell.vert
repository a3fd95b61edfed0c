#version 410 core
// The base mesh (FUR_BASE) and the shells: one instanced draw, gl_InstanceID is the shell index
// (u_shell_first shifts it for tests that draw one shell). Shell i of N sits at height
// h = (i + 0.5) / N of the strands, moved out along the normal and bent like them; what depends
// on h alone (colour, self-shadowing) goes to the fragment shader flat, computed once a vertex.
#include "fur.glsl"

in vec3 in_position;
in vec3 in_normal;

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform int u_shells;
uniform int u_shell_first;

out vec3 v_root;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_dir;
flat out float v_h;
flat out float v_occlusion;
flat out vec3 v_h_color;

void main() {
    vec3 n = normalize(in_normal);
#ifdef FUR_BASE
    float h = 0.0;
#else
    float h = (float(u_shell_first + gl_InstanceID) + 0.5) / float(max(u_shells, 1));
#endif
    vec3 dir;
    vec3 p = in_position + fur_strand(in_position, n, h, dir);
    v_root = in_position;
    v_h = h;
    v_occlusion = fur_occlusion(h);
    v_h_color = fur_h_color(h);
    v_world = (u_model * vec4(p, 1.0)).xyz;
    v_normal = u_normal_matrix * n;
    v_dir = mat3(u_model) * dir;
    gl_Position = u_mvp * vec4(p, 1.0);
}
