#version 410 core
// The multisampled output into a single-sample target, for frame.copy() and for reading it
// (Renderer.readable): the colour resolved (the mean of the samples) and the depth of sample 0
// -- what glBlitFramebuffer gives on llvmpipe, whose blitter instead JIT-compiles its shaders
// in every process (~150 ms, not disk-cached) and resolves 3x slower. A target without depth
// takes the colour alone.
#include "samples.glsl"

uniform sampler2DMS t_samples;
uniform sampler2DMS t_depth;
uniform int u_samples;
out vec4 f_color;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    f_color = sample_mean(t_samples, p, u_samples);
    gl_FragDepth = texelFetch(t_depth, p, 0).r;
}
