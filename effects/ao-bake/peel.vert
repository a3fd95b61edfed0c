#version 410 core
// Depth peeling, one layer: the mesh seen along -u_dir through an orthographic box.
in vec3 in_position;
uniform mat4 u_dir_mvp;
void main() { gl_Position = u_dir_mvp * vec4(in_position, 1.0); }
