#version 410 core
// Adds this direction's (weight * visible, weight) to the running sums (ping-pong targets).
uniform sampler2D t_acc;
flat in vec2 v_add;
out vec4 f_acc;
void main() {
    vec2 prev = texelFetch(t_acc, ivec2(gl_FragCoord.xy), 0).rg;
    f_acc = vec4(prev + v_add, 0.0, 1.0);
}
