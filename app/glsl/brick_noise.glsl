#ifndef SP_BRICK_NOISE_GLSL
#define SP_BRICK_NOISE_GLSL
// The lecture's noisy brick (steps 4-7) on top of brick.glsl: noise-modulated brick colour,
// per-brick colour variation, black spots (dirt) and curvy mortar lines. Every helper is the
// identity at amount 0, and callers skip them then, so the plain brick stays bit-identical.
#include "brick.glsl"
#include "fbm.glsl"

// curvy edges: the object-space position displaced by 2D noise (amplitude in bricks)
vec2 brick_curvy_position(vec2 mc_position, vec2 brick_size, float amplitude, float frequency) {
    vec2 q = mc_position * frequency;
    vec2 d = vec2(gradient_noise(q, 1), gradient_noise(q + vec2(31.7, 17.3), 1));
    return mc_position + amplitude * brick_size * d;
}

// the brick's integer cell (row shift included) for per-brick randomness
ivec2 brick_cell(vec2 position) {
    return ivec2(floor(position));
}

// brick colour modulated by fBm (amount 0..1 scales brightness by 1 +- amount) and by a random
// per-brick factor (variation 0..1)
vec3 brick_noisy_color(vec3 color, vec2 mc_position, vec2 position, float amount,
                       float frequency, float variation) {
    float n = fbm(mc_position * frequency, 2, 4);
    vec3 c = color * max(1.0 + amount * 1.5 * n, 0.0);
    vec3 h = hash_to_float(hash_lattice(brick_cell(position)));
    c *= 1.0 - variation * h.x;
    c = mix(c, c * vec3(1.0, 0.78, 0.62), variation * h.y);   // browner bricks here and there
    return c;
}

// dirt: 1 on clean surface, down to 0.08 in the black spots; density = the covered share, size =
// spot scale in object units. The threshold is the (1 - density) quantile of this fBm (std 0.2,
// close to normal), by the logistic approximation of the normal quantile.
float brick_dirt(vec2 mc_position, float density, float size) {
    float n = fbm(mc_position / max(size, 1e-4) + vec2(5.3, 1.7), 2, 3, 0.5, 2.0);
    float d = clamp(density, 1e-3, 1.0 - 1e-3);
    float threshold = 0.2 * 0.6266 * log((1.0 - d) / d);
    float spot = smoothstep(threshold - 0.03, threshold + 0.03, n);
    return 1.0 - 0.92 * spot;
}

#endif
