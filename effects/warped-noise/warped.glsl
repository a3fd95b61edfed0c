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
//    Measured (tests/test_warped_contraction.py) on the presets: Jacobian determinant in
//    [0.58, 12.2], singular values in [0.44, 0.92 (1 + s)] (the old nearest-point map folded:
//    determinant down to -7.8). A convex bend still fans the noise out smoothly on its outer side:
//    the push there (about s w) must turn from one segment's normal to the next.
// 2. domain warping (noise fed by noise): q <- q + k * (fbm(q + o1), fbm(q + o2), fbm(q + o3)),
//    repeated u_warp_iterations times.
#include "fbm.glsl"

uniform vec2 u_p0;
uniform vec2 u_p1;
uniform vec2 u_p2;
uniform vec2 u_p3;
uniform float u_curve_strength;
uniform float u_falloff;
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

// one segment's share of the contraction (see the top): win(u, v) m(v) n
vec2 segment_push(vec2 p, vec2 a, vec2 b, float s, float w, float R, float hj, float he,
                  bool first, bool last) {
    vec2 ab = b - a;
    float len = max(length(ab), 1e-6);
    vec2 t = ab / len;
    vec2 n = vec2(-t.y, t.x);
    float u = dot(p - a, t);
    float v = dot(p - a, n);
    float cone = 0.5 * v * 0.5 * v;
    float u0 = first ? -0.5 * he : 0.0;
    float u1 = last ? len + 0.5 * he : len;
    float h0 = sqrt((first ? he * he : hj * hj) + cone);
    float h1 = sqrt((last ? he * he : hj * hj) + cone);
    float win = 0.5 * (tanh(clamp((u - u0) / h0, -9.0, 9.0)) - tanh(clamp((u - u1) / h1, -9.0, 9.0)));
    float m = s * w * tanh(clamp(v / w, -9.0, 9.0)) * exp(-(v * v) / (R * R));
    return win * m * n;
}

// contraction towards the polyline (object units, x/y only): the sum of the segments' pushes
vec3 contract(vec3 p) {
    if (u_curve_strength <= 0.0) return p;
    float s = u_curve_strength;
    float w = max(u_falloff, 1e-4);
    float R = 3.0 * (1.0 + s) * w;
    float hj = w * sqrt(1.0 + s);
    float he = s * w;
    vec2 d = segment_push(p.xy, u_p0, u_p1, s, w, R, hj, he, true, false)
           + segment_push(p.xy, u_p1, u_p2, s, w, R, hj, he, false, false)
           + segment_push(p.xy, u_p2, u_p3, s, w, R, hj, he, false, true);
    return vec3(p.xy + d, p.z);
}

// the noise value in [-1, 1] at object-space point p (time offsets the third coordinate)
float warped_noise(vec3 p) {
    vec3 q = contract(p) * u_frequency + vec3(0.0, 0.0, u_speed * u_time);
    for (int i = 0; i < 4; ++i) {
        if (i >= u_warp_iterations || u_warp_strength == 0.0) break;
        // the three fbm offsets in a loop, not three calls: llvmpipe then compiles fbm (and
        // every noise type behind it) once here instead of three times (JIT time ~1/2)
        vec3 o;
        for (int j = 0; j < 3; ++j) {
            vec3 offset = j == 0 ? vec3(1.7, 9.2, 3.1) : (j == 1 ? vec3(8.3, 2.8, 5.9)
                                                                 : vec3(4.4, 6.6, 0.7));
            o[j] = fbm(q + offset, u_noise_type, u_octaves);
        }
        q += u_warp_strength * o;
    }
    return fbm(q, u_noise_type, u_octaves);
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
