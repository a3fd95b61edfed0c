#version 410 core
// Wireframe overlay of the host (not an effect): the mesh again, pulled a little towards the
// camera so its edges win the depth test against the effect's own surface.
in vec3 in_position;

uniform mat4 u_mvp;
uniform float u_depth_bias;

void main() {
    gl_Position = u_mvp * vec4(in_position, 1.0);
    gl_Position.z -= u_depth_bias * gl_Position.w;
}
