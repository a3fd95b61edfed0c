#version 410 core
// The present pass of a multisampled output: each pixel's samples averaged (as copy_ms.frag and
// glBlitFramebuffer resolve) and encoded to sRGB in one pass -- present.frag's encoding,
// without first writing the mean to a single-sample texture and reading it back (one program
// and one full-screen pass fewer per frame; the copy is made only when something reads it).
#include "color.glsl"
#include "samples.glsl"

uniform sampler2DMS t_samples;
uniform int u_samples;    // the samples the texture really has
uniform ivec2 u_origin;   // the viewport's lower-left corner in the destination framebuffer
uniform int u_divisor;    // render scale 1/u_divisor: each texel fills u_divisor^2 pixels
out vec4 f_color;

void main() {
    vec4 mean = sample_mean(t_samples, (ivec2(gl_FragCoord.xy) - u_origin) / u_divisor,
                            u_samples);
    f_color = vec4(linear_to_srgb(clamp(mean.rgb, 0.0, 1.0)), 1.0);
}
