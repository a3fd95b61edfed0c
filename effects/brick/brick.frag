#version 410 core
// Brick or mortar from the object-space x/y position, times the vertex lighting; the lecture's
// noisy brick steps (colour noise, per-brick variation, dirt, curvy edges) when enabled. With
// every noise parameter at 0 the code is the plain Orange Book brick, bit for bit.
//
// BRICK_NOISE selects the variant at compile time: llvmpipe executes both sides of a branch on
// a uniform, so a plain brick that merely *contains* the fBm code costs ~3x per frame.
#ifndef BRICK_NOISE
#define BRICK_NOISE 1
#endif
#include "brick_noise.glsl"   // unconditionally: the preprocessor's include-once ignores #if

uniform vec3 u_brick_color;   // linear (the host converts the sRGB parameter)
uniform vec3 u_mortar_color;
uniform vec2 u_brick_size;
uniform vec2 u_brick_pct;
uniform int u_antialias;
uniform float u_color_noise;
uniform float u_color_noise_frequency;
uniform float u_brick_variation;
uniform float u_dirt_density;
uniform float u_dirt_size;
uniform float u_edge_amplitude;
uniform float u_edge_frequency;

in vec2 v_mc_position;
in float v_light_intensity;
out vec4 f_color;

void main() {
    vec2 mc = v_mc_position;
#if BRICK_NOISE
    if (u_edge_amplitude > 0.0) {
        mc = brick_curvy_position(mc, u_brick_size, u_edge_amplitude, u_edge_frequency);
    }
#endif
    vec2 position = brick_coords(mc, u_brick_size);
    vec2 footprint = fwidth(v_mc_position / u_brick_size);
    float brick = brick_mask(position, footprint, u_brick_pct, u_antialias != 0);
    vec3 brick_color = u_brick_color;
#if BRICK_NOISE
    if (u_color_noise > 0.0 || u_brick_variation > 0.0) {
        brick_color = brick_noisy_color(brick_color, v_mc_position, position, u_color_noise,
                                        u_color_noise_frequency, u_brick_variation);
    }
#endif
    vec3 color = mix(u_mortar_color, brick_color, brick);
#if BRICK_NOISE
    if (u_dirt_density > 0.0) color *= brick_dirt(v_mc_position, u_dirt_density, u_dirt_size);
#endif
    f_color = vec4(color * v_light_intensity, 1.0);
}
