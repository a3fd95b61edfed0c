#version 410 core
// Displacement mapping, vertex stage: everything stays in object space for the prism GS.
in vec3 in_position;
in vec3 in_normal;
in vec2 in_uv;

out vec3 v_object;
out vec3 v_object_normal;
out vec2 v_uv;

void main() {
    v_object = in_position;
    v_object_normal = in_normal;
    v_uv = in_uv;
    gl_Position = vec4(in_position, 1.0);
}
