#version 410 core
// frame.copy() of the multisampled output into a single-sample target: the colour resolved (the
// mean of the samples, as resolve.frag) and the depth of sample 0 -- what glBlitFramebuffer
// gives on llvmpipe, whose blitter instead JIT-compiles its shaders in every process (~150 ms,
// not disk-cached) and resolves 3x slower (47 vs ~15 ms a copy at 1280x800, 4x).
uniform sampler2DMS t_samples;
uniform sampler2DMS t_depth;
uniform int u_samples;
out vec4 f_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < u_samples; ++i)
        sum += texelFetch(t_samples, p, i);
    f_color = sum / float(u_samples);
    gl_FragDepth = texelFetch(t_depth, p, 0).r;
}
