#version 410 core
// The common mesh vertex shader: world-space position and normal, object-space position, UV.
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;

out vec3 v_world;
out vec3 v_normal;
out vec3 v_object;
out vec3 v_object_normal;
out vec2 v_uv;

void main() {
    v_world = (u_model * vec4(in_position, 1.0)).xyz;
    v_normal = u_normal_matrix * in_normal;
    v_object = in_position;
    v_object_normal = in_normal;
    v_uv = in_uv;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
