#version 410 core
// The mesh with its baked ambient occlusion (in_ao, bound by the host from the bake "ao")
// and, for the reference/error views, the CPU rays' value (in_ao_ref).
in vec3 in_position;
in vec3 in_normal;
in float in_ao;
in float in_ao_ref;

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;

out vec3 v_normal;
out float v_ao;
out float v_ao_ref;

void main() {
    v_normal = u_normal_matrix * in_normal;
    v_ao = in_ao;
    v_ao_ref = in_ao_ref;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
