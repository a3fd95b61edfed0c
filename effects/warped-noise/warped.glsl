#ifndef SP_WARPED_NOISE_GLSL
#define SP_WARPED_NOISE_GLSL
// Noise whose frequency varies over the domain, two ways:
// 1. contraction towards a polyline p0-p1-p2-p3 (object-space x/y), a smooth (C-infinity) map
//    p -> p + sum_i win_i(u_i, v_i) m(v_i) n_i over the segments i, where n_i is segment i's unit
//    normal, v_i the signed distance to its (infinite) line, u_i the arc length along it, and
//    m(v) = s w tanh(v / w) exp(-(v / R)^2)  (s strength, w falloff, R = 3 (1 + s) w).
//    Across a straight stretch the distance v becomes v + m(v): slope 1 + s at the curve, so the
//    noise is compressed towards the curve (its frequency across it raised by up to 1 + s); the
//    push fades back to 0 beyond R, with slope above -0.29 (no fold, stretch < 1.4x).
//    win_i = (tanh((u - u0) / h0) - tanh((u - u1) / h1)) / 2 is a soft window over the segment:
//    at an inner vertex the edge is at the vertex with width hj = w sqrt(1 + s), so collinear
//    neighbours add up to exactly one straight segment and a bend blends the two pushes; at a
//    free end it reaches he / 2 past the end with width he = s w, so the band tapers off along
//    the line instead of wrapping around the end (a nearest-point push is radial there: a lens
//    with starburst streaks; a nearest-segment switch folds the map on the inner side of a bend).
//    The widths grow with |v| (sqrt(h^2 + (v / 2)^2)): the fade is gentler far from the line.
//    Each interior vertex is rounded by a circular fillet (make_fillet: radius corner_radius or
//    2 s w, clamped so its tangent points stay within half of either segment) with its own push
//    along the arc's radial normal (fillet_push), windowed by the straight pieces' edge steps, so
//    a straight vertex adds up to one segment exactly. On the inner side of a bend the straight
//    windows' edges move back to the vertex (fillet_shift) and the arc's push is held below
//    0.3 rho and faded out at its centre, so nothing is carried past the centre.
//    Measured (tests/test_warped_contraction.py) on the presets: Jacobian determinant in
//    [0.60, 15.7], singular values >= 0.49. The outer side of a convex bend is still fanned, less:
//    singular-value ratio 3-4 w outside a vertex 2.1-2.2 (sharp corner 2.6-2.8, beside a straight
//    line 1.0-1.15): the push there (about s w = 0.6) turns around a centre at most ~1 away.
// 2. domain warping (noise fed by noise): q <- q + k * (fbm(q + o1), fbm(q + o2), fbm(q + o3)),
//    repeated u_warp_iterations times.
#include "fbm.glsl"

uniform vec2 u_p0;
uniform vec2 u_p1;
uniform vec2 u_p2;
uniform vec2 u_p3;
uniform float u_curve_strength;
uniform float u_falloff;
uniform float u_corner_radius;
uniform float u_warp_strength;
uniform int u_warp_iterations;
uniform float u_frequency;
uniform int u_octaves;
uniform int u_noise_type;
uniform float u_speed;
uniform float u_time;

// distance from p to segment ab and its gradient (unit vector away from the segment)
float segment_distance(vec2 p, vec2 a, vec2 b, out vec2 grad) {
    vec2 ab = b - a;
    float t = clamp(dot(p - a, ab) / max(dot(ab, ab), 1e-12), 0.0, 1.0);
    vec2 d = p - (a + t * ab);
    float len = length(d);
    grad = len > 1e-9 ? d / len : vec2(0.0);
    return len;
}

// a rounded interior vertex: the circular fillet of radius rho tangent to the segments a-v and
// v-b at t1 = v - tau ta and t2 = v + tau tb (tau = rho tan(theta / 2), theta the turn), centre c
struct Fillet {
    float rho;
    float tau;
    vec2 t1;
    vec2 t2;
    vec2 c;
    vec2 ta;
    vec2 tb;
    float turn;
    float side;   // +1: the centre lies left of the segments (n side), -1: right
};

// rho: corner_radius, or 0 for 2 s w; at most what keeps tau within half of either segment
Fillet make_fillet(vec2 a, vec2 v, vec2 b, float rho0) {
    Fillet f;
    float la = max(length(v - a), 1e-6);
    float lb = max(length(b - v), 1e-6);
    f.ta = (v - a) / la;
    f.tb = (b - v) / lb;
    float cr = f.ta.x * f.tb.y - f.ta.y * f.tb.x;
    f.turn = abs(atan(cr, dot(f.ta, f.tb)));
    float tn = tan(0.5 * min(f.turn, 3.1));
    f.rho = max(min(rho0, 0.5 * min(la, lb) / max(tn, 1e-6)), 1e-5);
    f.tau = f.rho * tn;
    f.t1 = v - f.tau * f.ta;
    f.t2 = v + f.tau * f.tb;
    f.side = cr >= 0.0 ? 1.0 : -1.0;
    f.c = f.t1 + f.side * f.rho * vec2(-f.ta.y, f.ta.x);
    return f;
}

// tanh of x in [-9, 9] (every caller clamps) with one exp: Mesa's built-in takes two
// ((e^x - e^-x) / (e^x + e^-x)), and llvmpipe inlines each exp as a polynomial at each of the
// contraction's tanh call sites (the same value to float rounding; JIT ~-10 ms, frames ~-3%)
float tanh9(float x) {
    return 1.0 - 2.0 / (exp(2.0 * x) + 1.0);
}

// soft step 0.5 (1 + tanh(x)): a segment's window is sstep((u - u0) / h0) - sstep((u - u1) / h1)
float sstep(float x) {
    return 0.5 + 0.5 * tanh9(clamp(x, -9.0, 9.0));
}

// how far a window edge at a fillet's tangent point moves towards the vertex at signed distance
// v from the segment's line: 0 on the curve and outside the bend, 1 deeper than rho / 2 inside
// it, where the two segments' pushes then overlap as at a sharp corner (edges through the centre
// c made their pushes converge there: the noise smeared along the bend, anisotropy 4 round c)
float fillet_shift(Fillet f, float v) {
    return sstep((f.side * v - 0.5 * f.rho) / (0.4 * f.rho));
}

// the length of segment ab as segment_push uses it
float segment_length(vec2 a, vec2 b) {
    return max(length(b - a), 1e-6);
}

// the profile of the push across the curve
float push_profile(float v, float s, float w, float R) {
    return s * w * tanh9(clamp(v / w, -9.0, 9.0)) * exp(-(v * v) / (R * R));
}

// one straight piece's share of the contraction (see the top): win(u, v) m(v) n, the window from
// u0 to u1 along the segment from a, of direction t and length len (f0, f1: the fillets at its
// start and end, unused at a free end)
vec2 segment_push(vec2 p, vec2 a, vec2 t, float len, float s, float w, float R, float hj,
                  float he, bool first, bool last, Fillet f0, Fillet f1) {
    vec2 n = vec2(-t.y, t.x);
    float u = dot(p - a, t);
    float v = dot(p - a, n);
    float cone = 0.5 * v * 0.5 * v;
    float u0 = first ? -0.5 * he : f0.tau * (1.0 - fillet_shift(f0, v));
    float u1 = last ? len + 0.5 * he : len - f1.tau * (1.0 - fillet_shift(f1, v));
    float h0 = sqrt((first ? he * he : hj * hj) + cone);
    float h1 = sqrt((last ? he * he : hj * hj) + cone);
    float win = sstep((u - u0) / h0) - sstep((u - u1) / h1);
    return win * push_profile(v, s, w, R) * n;
}

// a fillet's share: the same profile of the distance vi = rho - r to the arc (r = |p - c|), along
// the arc's normal (radial), windowed by the product of the two straight pieces' edge steps (the
// wedge between the normals at t1 and t2). Inside the arc the push (towards c) is held below
// 0.3 rho (G tanh(m / G), the same slope s at the arc) and faded out near c by
// k(r) = 1 - exp(-(r / 0.7 rho)^4), so that it cannot carry points past the centre.
vec2 fillet_push(vec2 p, Fillet f, float s, float w, float R, float hj) {
    vec2 na = vec2(-f.ta.y, f.ta.x);
    vec2 nb = vec2(-f.tb.y, f.tb.x);
    float l1 = dot(p - f.t1, f.ta);
    float v1 = dot(p - f.t1, na);
    float l2 = dot(f.t2 - p, f.tb);
    float v2 = dot(p - f.t2, nb);
    float e1 = sstep((l1 - f.tau * fillet_shift(f, v1)) / sqrt(hj * hj + 0.25 * v1 * v1));
    float e2 = sstep((l2 - f.tau * fillet_shift(f, v2)) / sqrt(hj * hj + 0.25 * v2 * v2));
    // e1 e2 alone leaves a sliver of double weight e1 (1 - e1) at a straight vertex; the second
    // term cancels it there (beta = 1 for a straight vertex, under 1e-4 past a turn of 0.75 rad)
    float beta = exp(-f.turn * f.turn / 0.0625);
    float win = e1 * e2 - beta * (1.0 - e1) * (1.0 - e2);
    vec2 d = p - f.c;
    float r = length(d);
    float vi = f.rho - r;
    float m = push_profile(vi, s, w, R);
    float G = 0.3 * f.rho;
    if (vi > 0.0) m = G * tanh9(clamp(m / G, -9.0, 9.0));
    float x = r / (0.7 * f.rho);
    float x2 = x * x;
    float k = x2 * x2 < 1e-3 ? x2 * x2 * (1.0 - 0.5 * x2 * x2) : 1.0 - exp(-x2 * x2);
    return -(win * m * k / max(r, 1e-12)) * d;
}

// the two fillets of the polyline p0-p1-p2-p3 (uniform values only; computed outside the loops
// below: inside them llvmpipe evaluated them per pixel lane, frames +10%. Computed on the CPU
// and passed as uniforms instead, the program took ~25 ms longer to JIT, not less)
void polyline_fillets(out Fillet f1, out Fillet f2) {
    float s = u_curve_strength;
    float w = max(u_falloff, 1e-4);
    float rho0 = u_corner_radius > 0.0 ? u_corner_radius : 2.0 * s * w;
    f1 = make_fillet(u_p0, u_p1, u_p2, rho0);
    f2 = make_fillet(u_p1, u_p2, u_p3, rho0);
}

// the polyline's pieces are summed in loops with a uniform bound, not five inline calls:
// llvmpipe JIT-compiles every inlined copy, and Mesa unrolls a loop of a constant count with a
// body this small. effect.py sets it to the polyline's 3 segments (the initializer is for the
// tests' GLSL harness).
// The trade, measured against the same loops unrolled (a constant bound): JIT ~-20 ms, steady
// frames with the curve on ~10-15% slower (still faster than the five inline calls were, with
// the fbm loop below).
uniform int u_segments = 3;

// point i of the polyline p0-p1-p2-p3 (a chain of selects: an array indexed by a loop counter
// makes Mesa unroll the loop)
vec2 polyline_point(int i) {
    return i == 0 ? u_p0 : (i == 1 ? u_p1 : (i == 2 ? u_p2 : u_p3));
}

// contraction towards the rounded polyline (object units, x/y only): the sum of the pieces' pushes
// (in the order the five inline calls were summed: segments 0, 1, 2, then fillets 1, 2)
vec3 contract(vec3 p) {
    // before the early return, so the overlay's polyline_fillets (plane.frag) is the same
    // computation in a dominating block and the compiler keeps one copy (JIT -30 ms)
    Fillet f1, f2;
    polyline_fillets(f1, f2);
    if (u_curve_strength <= 0.0) return p;
    float s = u_curve_strength;
    float w = max(u_falloff, 1e-4);
    float R = 3.0 * (1.0 + s) * w;
    float hj = w * sqrt(1.0 + s);
    float he = s * w;
    // the segments' lengths and directions, outside the loop (as the fillets)
    vec3 l = vec3(segment_length(u_p0, u_p1), segment_length(u_p1, u_p2),
                  segment_length(u_p2, u_p3));
    vec2 t0 = (u_p1 - u_p0) / l.x, t1 = (u_p2 - u_p1) / l.y, t2 = (u_p3 - u_p2) / l.z;
    vec2 d = vec2(0.0);
    for (int i = 0; i < u_segments; ++i) {
        // the fillets at the segment's ends (the one not read at a free end: either)
        Fillet fa = i == 2 ? f2 : f1;
        Fillet fb = i == 0 ? f1 : f2;
        d += segment_push(p.xy, polyline_point(i), i == 0 ? t0 : (i == 1 ? t1 : t2),
                          i == 0 ? l.x : (i == 1 ? l.y : l.z), s, w, R, hj, he,
                          i == 0, i == u_segments - 1, fa, fb);
    }
    for (int i = 0; i < u_segments - 1; ++i)
        d += fillet_push(p.xy, i == 0 ? f1 : f2, s, w, R, hj);
    return vec3(p.xy + d, p.z);
}

// distance from p to the rounded polyline (the overlay draws it)
float rounded_polyline_distance(vec2 p) {
    Fillet f1, f2;
    polyline_fillets(f1, f2);
    vec2 g;
    float d = min(segment_distance(p, u_p0, f1.t1, g),
                  min(segment_distance(p, f1.t2, f2.t1, g), segment_distance(p, f2.t2, u_p3, g)));
    for (int i = 0; i < 2; ++i) {
        Fillet f = i == 0 ? f1 : f2;
        if (dot(p - f.t1, f.ta) >= 0.0 && dot(f.t2 - p, f.tb) >= 0.0)
            d = min(d, abs(length(p - f.c) - f.rho));
    }
    return d;
}

// the noise value in [-1, 1] at object-space point p (time offsets the third coordinate)
float warped_noise(vec3 p) {
    vec3 q = contract(p) * u_frequency + vec3(0.0, 0.0, u_speed * u_time);
    // every fbm in one loop, one call site: the three offsets' fbm of each warp step, then the
    // final fbm of q (k = 3 n), the same values in the same order. llvmpipe compiles fbm (and
    // every noise type behind it) once per call site: the three offsets in a loop halved the JIT
    // time; folding the final fbm in saves ~25 ms more, and frames are ~5-10% faster
    int n = u_warp_strength == 0.0 ? 0 : clamp(u_warp_iterations, 0, 4);
    vec3 o;
    float v = 0.0;
    for (int k = 0; k <= 12; ++k) {
        int j = k - 3 * (k / 3);
        bool done = k == 3 * n;
        vec3 offset = j == 0 ? vec3(1.7, 9.2, 3.1) : (j == 1 ? vec3(8.3, 2.8, 5.9)
                                                             : vec3(4.4, 6.6, 0.7));
        v = fbm(done ? q : q + offset, u_noise_type, u_octaves);
        if (done) break;
        o[j] = v;
        if (j == 2) q += u_warp_strength * o;
    }
    return v;
}

uniform vec3 u_color_low;    // linear
uniform vec3 u_color_mid;
uniform vec3 u_color_high;

vec3 warped_ramp(float n) {
    float t = 0.5 + 0.5 * n;
    vec3 c = mix(u_color_low, u_color_mid, smoothstep(0.2, 0.55, t));
    return mix(c, u_color_high, smoothstep(0.55, 0.85, t));
}

#endif
