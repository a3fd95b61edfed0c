#version 410 core
// Full-screen views of the noise explorer, one program each (EXPLORER_GRAPH):
//   slice (EXPLORER_GRAPH 0): grey = 0.5 + 0.5 n in *linear* light, n at q = (x, y, 0) where the image
//       spans y in [-1, 1] object units (x scaled by the aspect ratio) -- tested pixel-exact
//       against app/noise_ref.py;
//   graph (EXPLORER_GRAPH 1): the curve n(x) along y = z = 0 as an anti-aliased line over the lattice
//       grid, optionally with every octave's contribution as its own coloured curve.
#include "explorer.glsl"

#ifndef EXPLORER_GRAPH
#define EXPLORER_GRAPH 0
#endif

uniform bool u_show_octaves;
uniform float u_line_width;
uniform vec2 u_resolution;

in vec2 v_uv;
out vec4 f_color;

float aspect() { return u_resolution.x / u_resolution.y; }

#if EXPLORER_GRAPH
// octave k's curve colour (a switch, not a const array: an array indexed by the octave loop's
// counter makes Mesa unroll the loop, inlining every noise function ten times over)
vec3 octave_color(int k) {
    switch (k) {
        case 0: return vec3(0.90, 0.20, 0.15);
        case 1: return vec3(0.95, 0.55, 0.10);
        case 2: return vec3(0.85, 0.80, 0.10);
        case 3: return vec3(0.30, 0.80, 0.20);
        case 4: return vec3(0.10, 0.70, 0.70);
        case 5: return vec3(0.20, 0.45, 0.95);
        case 6: return vec3(0.55, 0.30, 0.95);
        case 7: return vec3(0.90, 0.30, 0.75);
        case 8: return vec3(0.60, 0.60, 0.60);
        default: return vec3(0.70, 0.45, 0.30);
    }
}

const float GRAPH_RANGE = 1.25;   // the graph shows values in [-1.25, 1.25]

// object-space x of a pixel column (the same mapping as the slice view)
float graph_x(float px) { return (px / u_resolution.x * 2.0 - 1.0) * aspect(); }

// value -> pixel row
float graph_row(float v) { return (v / GRAPH_RANGE * 0.5 + 0.5) * u_resolution.y; }

// coverage of a line of width w pixels through the curve samples at px-1, px, px+1
float curve_alpha(vec3 rows, float py, float w) {
    float slope = 0.5 * (rows.z - rows.x);
    float d = abs(py - rows.y) / sqrt(1.0 + slope * slope);
    // a curve steeper than the pixel also covers the span between its neighbours
    float lo = min(min(rows.x, rows.z), rows.y), hi = max(max(rows.x, rows.z), rows.y);
    if (py > 0.5 * (lo + rows.y) && py < 0.5 * (hi + rows.y)) d = min(d, 0.0);
    return clamp(0.5 * w + 0.5 - d, 0.0, 1.0);
}

vec3 graph(vec2 px) {
    // background and grid: lattice lines of the first octave, y = 0 and y = +-1
    vec3 c = vec3(0.012, 0.013, 0.018);
    float x = graph_x(px.x);
    float cell = explorer_point(vec3(x, 0.0, 0.0)).x;
    float cell_px = u_frequency * aspect() * 2.0 / u_resolution.x;   // cells per pixel
    float gx = abs(fract(cell + 0.5) - 0.5) / max(cell_px, 1e-6);
    c = mix(c, vec3(0.06), clamp(1.0 - gx, 0.0, 1.0) * step(cell_px, 0.25));
    float gy0 = abs(px.y - graph_row(0.0));
    float gy1 = min(abs(px.y - graph_row(1.0)), abs(px.y - graph_row(-1.0)));
    c = mix(c, vec3(0.10), clamp(1.0 - gy0, 0.0, 1.0));
    c = mix(c, vec3(0.045), clamp(1.0 - gy1, 0.0, 1.0));

    // the fbm at the pixel column and its two neighbours, octave by octave: octave k's share
    // is gain^k n_k / norm (drawn as its own curve), the sum is the fbm. One loop over the
    // octaves, one over the three columns: neither is unrolled, so the noise functions are
    // compiled once here, not once per octave and column.
    vec4 shift = explorer_shift();
    float norm = explorer_norm();
    vec4 p0 = explorer_point(vec3(graph_x(px.x - 1.0), 0.0, 0.0));
    vec4 p1 = explorer_point(vec3(x, 0.0, 0.0));
    vec4 p2 = explorer_point(vec3(graph_x(px.x + 1.0), 0.0, 0.0));
    float amp = 1.0;
    vec3 total = vec3(0.0);
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        if (k >= u_octaves) break;
        vec3 n;
        for (int j = 0; j < 3; ++j) n[j] = explorer_base(j == 0 ? p0 : (j == 1 ? p1 : p2));
        total += amp * n;
        if (u_show_octaves) {
            vec3 t = amp * n / norm;
            vec3 rows = vec3(graph_row(t.x), graph_row(t.y), graph_row(t.z));
            float a = curve_alpha(rows, px.y, max(1.0, 0.6 * u_line_width));
            c = mix(c, octave_color(k) * 0.8, a);
        }
        amp *= u_persistence;
        p0 = p0 * u_lacunarity + shift;
        p1 = p1 * u_lacunarity + shift;
        p2 = p2 * u_lacunarity + shift;
    }
    total = norm > 0.0 ? total / norm : vec3(0.0);
    vec3 rows = vec3(graph_row(total.x), graph_row(total.y), graph_row(total.z));
    c = mix(c, vec3(0.95), curve_alpha(rows, px.y, u_line_width));
    return c;
}

#endif

void main() {
    vec2 px = gl_FragCoord.xy;
#if EXPLORER_GRAPH
    f_color = vec4(graph(px), 1.0);
#else
    vec2 q = (px / u_resolution * 2.0 - 1.0) * vec2(aspect(), 1.0);
    float n = explorer_value(vec3(q, 0.0));
    f_color = vec4(vec3(0.5 + 0.5 * n), 1.0);
#endif
}
