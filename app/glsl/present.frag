#version 410 core
// The host's present pass: linear light -> sRGB, exactly once, for the window and for PNGs.
// texelFetch, not texture(): the output target has the viewport's size, so there is nothing to
// filter — and llvmpipe JIT-compiles an unfiltered fetch several times faster (cold start).
#include "color.glsl"

uniform sampler2D t_image;
uniform ivec2 u_origin;   // the viewport's lower-left corner in the destination framebuffer
uniform int u_divisor;    // render scale 1/u_divisor: each texel fills u_divisor^2 pixels
out vec4 f_color;

void main() {
    vec4 c = texelFetch(t_image, (ivec2(gl_FragCoord.xy) - u_origin) / u_divisor, 0);
    f_color = vec4(linear_to_srgb(clamp(c.rgb, 0.0, 1.0)), 1.0);
}
