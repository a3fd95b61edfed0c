#ifndef SP_BRICK_GLSL
#define SP_BRICK_GLSL
// The Orange Book's procedural brick pattern (Rost, "OpenGL Shading Language", ch. 6), as a
// reusable function so the noisy variants (dirt, curvy mortar) can build on it.

// Integral of the 1D pulse "1 where fract(x) < p": floor(x)*p + min(fract(x), p).
vec2 brick_integral(vec2 x, vec2 p) {
    return floor(x) * p + min(fract(x), p);
}

// Brick coordinates: position in units of bricks, odd rows shifted by half a brick.
vec2 brick_coords(vec2 mc_position, vec2 brick_size) {
    vec2 position = mc_position / brick_size;
    if (fract(position.y * 0.5) > 0.5) position.x += 0.5;
    return position;
}

// 1 inside a brick, 0 in the mortar. With antialias the pulse is box-filtered over the
// fragment's footprint, which removes the moire an aliased step makes at a distance.
// footprint = fwidth of the *unshifted* brick coordinates (mc_position / brick_size): the
// half-brick row shift is a discontinuity whose derivative would blur whole rows.
float brick_mask(vec2 position, vec2 footprint, vec2 brick_pct, bool antialias) {
    if (!antialias) {
        vec2 use_brick = step(fract(position), brick_pct);
        return use_brick.x * use_brick.y;
    }
    vec2 fw = max(footprint, vec2(1e-5));
    vec2 use_brick = (brick_integral(position + 0.5 * fw, brick_pct)
                    - brick_integral(position - 0.5 * fw, brick_pct)) / fw;
    return use_brick.x * use_brick.y;
}

#endif
