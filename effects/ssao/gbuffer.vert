#version 410 core
// Pass 1 of SSAO: view-space position and normal per vertex.
in vec3 in_position;
in vec3 in_normal;
uniform mat4 u_mvp;
uniform mat4 u_model_view;
uniform mat4 u_view;
uniform mat3 u_normal_matrix;
out vec3 v_pos;
out vec3 v_normal;
void main() {
    v_pos = (u_model_view * vec4(in_position, 1.0)).xyz;
    v_normal = mat3(u_view) * (u_normal_matrix * in_normal);
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
