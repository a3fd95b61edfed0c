#version 410 core
// Vertex shader for geometry-shader effects: everything in object space (the GS tests facing
// against u_eye_obj), plus the vertex id for the exact boundary test of adjacency.glsl.
in vec3 in_position;
in vec3 in_normal;

uniform mat4 u_mvp;

out vec3 v_object;
out vec3 v_object_normal;
flat out int v_id;

void main() {
    v_object = in_position;
    v_object_normal = in_normal;
    v_id = gl_VertexID;  // in an indexed draw: the index value
    gl_Position = u_mvp * vec4(in_position, 1.0);
}
