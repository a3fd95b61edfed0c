#version 410 core
// The multisampled output resolved into its single-sample copy: the mean of the samples, as
// glBlitFramebuffer resolves. A shader of ours, not the driver's blit: the driver's disk cache
// keeps it, where llvmpipe's blitter JIT-compiles its resolve shader again in every process
// (~40 ms of every `shaderplay render` and of the window's first frame).
uniform sampler2DMS t_samples;
uniform int u_samples;
out vec4 f_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 sum = vec4(0.0);
    for (int i = 0; i < u_samples; ++i)
        sum += texelFetch(t_samples, p, i);
    f_color = sum / float(u_samples);
}
