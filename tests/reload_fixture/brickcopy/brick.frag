#version 410 core
// Brick or mortar from the object-space x/y position, times the vertex lighting.
#include "brick.glsl"

uniform vec3 u_brick_color;   // linear (the host converts the sRGB parameter)
uniform vec3 u_mortar_color;
uniform vec2 u_brick_size;
uniform vec2 u_brick_pct;
uniform int u_antialias;

in vec2 v_mc_position;
in float v_light_intensity;
out vec4 f_color;

void main() {
    vec2 position = brick_coords(v_mc_position, u_brick_size);
    vec2 footprint = fwidth(v_mc_position / u_brick_size);
    float brick = brick_mask(position, footprint, u_brick_pct, u_antialias != 0);
    vec3 color = mix(u_mortar_color, u_brick_color, brick);
    f_color = vec4(color * v_light_intensity, 1.0);
}
