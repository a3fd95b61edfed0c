#version 410 core
// The host's present pass: linear light -> sRGB, exactly once, for the window and for PNGs.
#include "color.glsl"

uniform sampler2D t_image;
in vec2 v_uv;
out vec4 f_color;

void main() {
    vec4 c = texture(t_image, v_uv);
    f_color = vec4(linear_to_srgb(clamp(c.rgb, 0.0, 1.0)), 1.0);
}
