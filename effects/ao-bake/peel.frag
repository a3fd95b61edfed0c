#version 410 core
// Layer k of the depth peel: the nearest surface behind layer k-1 (t_prev; ignored for k = 0).
// Writes the fragment's (linear, orthographic) depth; cleared texels stay 1.0 = nothing.
uniform sampler2D t_prev;
uniform int u_first;
out vec4 f_depth;
void main() {
    if (u_first == 0) {
        float prev = texelFetch(t_prev, ivec2(gl_FragCoord.xy), 0).r;
        if (gl_FragCoord.z <= prev) discard;
    }
    f_depth = vec4(gl_FragCoord.z, 0.0, 0.0, 1.0);
}
