#version 410 core
// Displacement mapping, vertex stage: everything stays in object space for the prism GS
// (UVs come from the face table, prisms.py).
in vec3 in_position;
in vec3 in_normal;

out vec3 v_object;
out vec3 v_object_normal;

void main() {
    v_object = in_position;
    v_object_normal = in_normal;
    gl_Position = vec4(in_position, 1.0);
}
