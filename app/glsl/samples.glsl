#ifndef SP_SAMPLES_GLSL
#define SP_SAMPLES_GLSL
// The mean of a multisampled pixel's samples: how glBlitFramebuffer resolves colour, and the one
// definition the host's present pass (present_ms.frag) and copy (copy_ms.frag) share, so what
// the window shows and what a read or copy of the output returns are the same numbers.
vec4 sample_mean(sampler2DMS t, ivec2 p, int n) {
    vec4 sum = vec4(0.0);
    for (int i = 0; i < n; ++i)
        sum += texelFetch(t, p, i);
    return sum / float(n);
}
#endif
