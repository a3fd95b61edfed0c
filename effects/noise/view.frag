#version 410 core
// Full-screen views of the noise explorer:
//   u_view_mode 0 (slice): grey = 0.5 + 0.5 n in *linear* light, n at q = (x, y, 0) where the image
//       spans y in [-1, 1] object units (x scaled by the aspect ratio) -- tested pixel-exact
//       against app/noise_ref.py;
//   u_view_mode 1 (graph): the curve n(x) along y = z = 0 as an anti-aliased line over the lattice
//       grid, optionally with every octave's contribution as its own coloured curve.
#include "explorer.glsl"

uniform int u_view_mode;
uniform bool u_show_octaves;
uniform float u_line_width;
uniform vec2 u_resolution;

in vec2 v_uv;
out vec4 f_color;

const vec3 OCTAVE_COLORS[10] = vec3[10](
    vec3(0.90, 0.20, 0.15), vec3(0.95, 0.55, 0.10), vec3(0.85, 0.80, 0.10),
    vec3(0.30, 0.80, 0.20), vec3(0.10, 0.70, 0.70), vec3(0.20, 0.45, 0.95),
    vec3(0.55, 0.30, 0.95), vec3(0.90, 0.30, 0.75), vec3(0.60, 0.60, 0.60),
    vec3(0.70, 0.45, 0.30));

const float GRAPH_RANGE = 1.25;   // the graph shows values in [-1.25, 1.25]

float aspect() { return u_resolution.x / u_resolution.y; }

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

// every octave's contribution gain^k n_k / norm at x (the fbm is their sum)
void octave_terms(float x, out float terms[SP_FBM_MAX_OCTAVES], out float total) {
    vec4 p = explorer_point(vec3(x, 0.0, 0.0));
    vec4 shift = explorer_shift();
    float norm = explorer_norm();
    float amp = 1.0;
    total = 0.0;
    for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
        terms[k] = 0.0;
        if (k >= u_octaves) continue;
        float n = explorer_base(p);
        total += amp * n;
        terms[k] = amp * n / norm;
        amp *= u_persistence;
        p = p * u_lacunarity + shift;
    }
    total = norm > 0.0 ? total / norm : 0.0;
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

    float t0[SP_FBM_MAX_OCTAVES], t1[SP_FBM_MAX_OCTAVES], t2[SP_FBM_MAX_OCTAVES];
    float s0, s1, s2;
    octave_terms(graph_x(px.x - 1.0), t0, s0);
    octave_terms(x, t1, s1);
    octave_terms(graph_x(px.x + 1.0), t2, s2);
    if (u_show_octaves) {
        for (int k = 0; k < SP_FBM_MAX_OCTAVES; ++k) {
            if (k >= u_octaves) break;
            vec3 rows = vec3(graph_row(t0[k]), graph_row(t1[k]), graph_row(t2[k]));
            float a = curve_alpha(rows, px.y, max(1.0, 0.6 * u_line_width));
            c = mix(c, OCTAVE_COLORS[k] * 0.8, a);
        }
    }
    vec3 rows = vec3(graph_row(s0), graph_row(s1), graph_row(s2));
    c = mix(c, vec3(0.95), curve_alpha(rows, px.y, u_line_width));
    return c;
}

void main() {
    vec2 px = gl_FragCoord.xy;
    if (u_view_mode == 1) {
        f_color = vec4(graph(px), 1.0);
        return;
    }
    vec2 q = (px / u_resolution * 2.0 - 1.0) * vec2(aspect(), 1.0);
    float n = explorer_value(vec3(q, 0.0));
    f_color = vec4(vec3(0.5 + 0.5 * n), 1.0);
}
