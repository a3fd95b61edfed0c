#version 410 core
// The refracting mesh: world position and normal, Wyman's baked thickness along -normal (d_N).
in vec3 in_position;
in vec3 in_normal;
in float in_thickness;

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;

centroid out vec3 v_world;
centroid out vec3 v_normal;
centroid out float v_thickness;

void main() {
    v_world = (u_model * vec4(in_position, 1.0)).xyz;
    v_normal = u_normal_matrix * in_normal;
    v_thickness = in_thickness;
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
