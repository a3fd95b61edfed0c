#version 410 core
// warped-noise, full-screen 2D view: y in [-1, 1] object units (x scaled by the aspect), z = 0.
// display 0: colour ramp; 1: grey = 0.5 + 0.5 n in linear light (for measuring).
// Optionally the rounded polyline (the curve the contraction follows), the control polygon and
// its points drawn over it.
#include "warped.glsl"

uniform vec2 u_resolution;
uniform int u_display;
uniform bool u_show_curve;

in vec2 v_uv;
out vec4 f_color;

void main() {
    vec2 q = (gl_FragCoord.xy / u_resolution * 2.0 - 1.0) * vec2(u_resolution.x / u_resolution.y, 1.0);
    float n = warped_noise(vec3(q, 0.0));
    vec3 c = u_display == 1 ? vec3(0.5 + 0.5 * n) : warped_ramp(n);
    if (u_show_curve) {
        float px = 2.0 / u_resolution.y;   // object units per pixel
        vec2 g;
        // the curve the contraction follows (rounded at p1, p2), and faintly the control polygon
        float d = rounded_polyline_distance(q);
        float line = clamp(1.25 - d / px, 0.0, 1.0);
        float dc = min(segment_distance(q, u_p0, u_p1, g),
                       min(segment_distance(q, u_p1, u_p2, g), segment_distance(q, u_p2, u_p3, g)));
        float polygon = clamp(0.75 - dc / px, 0.0, 1.0);
        c = mix(c, vec3(1.0, 0.85, 0.2), 0.3 * polygon);
        float dp = min(min(length(q - u_p0), length(q - u_p1)), min(length(q - u_p2), length(q - u_p3)));
        float dot_ = clamp(4.5 - dp / px, 0.0, 1.0);
        float ring = clamp(1.5 - abs(dp / px - 5.0), 0.0, 1.0);
        c = mix(c, vec3(1.0, 0.85, 0.2), 0.8 * line);
        c = mix(c, vec3(0.0), ring);
        c = mix(c, vec3(1.0, 0.85, 0.2), dot_);
    }
    f_color = vec4(c, 1.0);
}
