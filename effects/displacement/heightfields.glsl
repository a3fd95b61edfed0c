#ifndef SP_HEIGHTFIELDS_GLSL
#define SP_HEIGHTFIELDS_GLSL
// The height fields h in [0, 1] of the displacement effect, one per compile-time variant
// (HEIGHT_FIELD; llvmpipe would evaluate every field of a run-time switch at every step).
// uv: the surface's texture coordinates; p: its object-space position (for solid noise).
//   0 sine      0.5 + 0.5 sin(2 pi ku u) sin(2 pi kv v)              (tests' analytic field)
//   1 bricks    brick.glsl's rows of bricks, bevelled, mortar at 0
//   2 noise     simplex fBm of the object-space position (seamless, needs no UVs)
//   3 pyramids  a checker of raised pyramids and sunken pits around 0.5
//   4 image     the red channel of t_height_map (16-bit maps keep their precision)
//   5 shell     1 everywhere: the prisms' tops (a raised copy of the mesh)
// (each field's library only: the noise library alone is ~25 KB of source for the GLSL front end
// to compile into every variant)
#if HEIGHT_FIELD == 1
#include "brick.glsl"
#elif HEIGHT_FIELD == 2
#include "fbm.glsl"
#endif

uniform vec2 u_tiling;           // k: pattern repeats per UV unit in u and v (noise: k.u / 2 cells per object unit)
uniform vec2 u_brick_pct;        // brick share of a cell (x, y), as in the brick effect
uniform float u_bevel;           // brick bevel width, in brick widths
uniform int u_noise_octaves;
uniform sampler2D t_height_map;  // linear data

const float TAU = 6.28318530718;

// HEIGHT_FIELD_SHARED_SAMPLES: the field is costly to compile (llvmpipe's JIT compiles each
// call site as a full inline copy: ~30 ms for the fBm), so callers should let samples share
// call sites through loops; the other fields are cheap, and run faster inline.
#if HEIGHT_FIELD == 2
#define HEIGHT_FIELD_SHARED_SAMPLES 1
#else
#define HEIGHT_FIELD_SHARED_SAMPLES 0
#endif

float height_field(vec2 uv, vec3 p) {
#if HEIGHT_FIELD == 0
    return 0.5 + 0.5 * sin(TAU * u_tiling.x * uv.x) * sin(TAU * u_tiling.y * uv.y);
#elif HEIGHT_FIELD == 1
    vec2 pos = brick_coords(uv * u_tiling, vec2(1.0, 0.5));
    vec2 f = fract(pos);
    vec2 inside = min(f, u_brick_pct - f) * vec2(1.0, 0.5);   // distance to the mortar, bricks
    return smoothstep(0.0, 1.0, clamp(min(inside.x, inside.y) / max(u_bevel, 1e-4), 0.0, 1.0));
#elif HEIGHT_FIELD == 2
    return clamp(0.5 + 1.4 * fbm(p * (0.5 * u_tiling.x), 3, u_noise_octaves), 0.0, 1.0);
#elif HEIGHT_FIELD == 3
    vec2 q = uv * u_tiling;
    vec2 f = abs(fract(q) - 0.5);
    float pyramid = 1.0 - 2.0 * max(f.x, f.y);              // 1 at the apex, 0 on the cell edge
    float up = mod(floor(q.x) + floor(q.y), 2.0) < 0.5 ? 1.0 : -1.0;
    return 0.5 + 0.5 * up * pyramid;
#elif HEIGHT_FIELD == 4
    return textureLod(t_height_map, uv * u_tiling, 0.0).r;
#else
    return 1.0;
#endif
}

#endif
