#version 410 core
// Pass 1: the unit view-space normal (and coverage in alpha).
uniform mat4 u_view;
in vec3 v_normal;
out vec4 f_gbuf;

void main() {
    f_gbuf = vec4(normalize(mat3(u_view) * normalize(v_normal)), 1.0);
}
