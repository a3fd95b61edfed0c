#version 410 core
// Displacement mapping, the prism edges: one flat colour, blended at half opacity.
uniform vec3 u_line_color;   // linear
out vec4 f_color;

void main() {
    f_color = vec4(u_line_color, 0.5);
}
