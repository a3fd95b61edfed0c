#ifndef SP_WARPED_NOISE_GLSL
#define SP_WARPED_NOISE_GLSL
// Noise whose frequency varies over the domain, two ways:
// 1. contraction towards a polyline p0-p1-p2-p3 (object-space x/y): a point at distance d from
//    the curve is moved away from it to distance D(d) = d + s w tanh(d / w) exp(-(d / R)^2)
//    (s strength, w falloff, R = 3 (1 + s) w): D'(0) = 1 + s, so the noise is compressed towards
//    the curve, its frequency across the curve raised by up to 1 + s; the displacement fades
//    back to 0 beyond R, where its slope stays above -0.29 (never folding, stretching < 1.4x). The
//    distance is a soft minimum over the segments, so the displacement is continuous at corners.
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

// soft minimum of the three segment distances (smoothing k) and its gradient
float polyline_distance(vec2 p, float k, out vec2 grad) {
    vec2 g0, g1, g2;
    float d0 = segment_distance(p, u_p0, u_p1, g0);
    float d1 = segment_distance(p, u_p1, u_p2, g1);
    float d2 = segment_distance(p, u_p2, u_p3, g2);
    float m = min(d0, min(d1, d2));
    vec3 w = exp(-(vec3(d0, d1, d2) - m) / k);
    float sw = w.x + w.y + w.z;
    grad = (w.x * g0 + w.y * g1 + w.z * g2) / sw;
    return max(m - k * log(sw), 0.0);
}

// contraction towards the polyline (object units, x/y only)
vec3 contract(vec3 p) {
    if (u_curve_strength <= 0.0) return p;
    float w = max(u_falloff, 1e-4);
    vec2 grad;
    float d = polyline_distance(p.xy, 0.5 * w, grad);
    float r = 3.0 * (1.0 + u_curve_strength) * w;
    float moved = u_curve_strength * w * tanh(d / w) * exp(-(d * d) / (r * r));   // D(d) - d
    return vec3(p.xy + moved * grad, p.z);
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
