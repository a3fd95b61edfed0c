#version 410 core
// Flat colour for the wireframe overlay (linear light, like everything before the present pass).
uniform vec4 u_color;
out vec4 f_color;

void main() {
    f_color = u_color;
}
