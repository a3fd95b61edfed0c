#version 410 core
// SSAO method 2: the pixels inside the on-screen image of the radius-R sphere around the
// receiver p are re-projected to 3D points q_i; the surface around each is approximated by a
// disk of radius r_i (oriented towards p, or perpendicular to the normal at q_i), or a sphere;
// each is projected onto p's hemisphere and the covered parts accumulate:
//   A = 1 - sum_i  (solid angle of element i) * cos(theta_p) / pi
// with the solid angle as the scaled disk area pi r^2 cos / d^2 or the exact spherical cap.
#include "ssao_common.glsl"

uniform int u_orientation;         // 0 towards the receiver, 1 perpendicular to the normal at q
uniform int u_shape;           // 0 disk, 1 sphere
uniform int u_coverage;           // 0 scaled disk area, 1 exact spherical cap
uniform int u_disk_radius_mode;     // 0 footprint (area each sample stands for), 1 fixed r
uniform float u_disk_radius;   // r for mode fixed; multiplier of the footprint radius otherwise

in vec2 v_uv;
out vec4 f_ao;

const float PI = 3.14159265358979;
const float GOLDEN = 2.39996322972865;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 g = texelFetch(t_pos, px, 0);
    if (g.w == 0.0) { f_ao = vec4(1.0); return; }
    vec3 p = g.xyz;
    vec3 n = normalize(texelFetch(t_normal, px, 0).xyz);
    float rot = texelFetch(t_noise, px % 4, 0).x * 2.0 * PI;
    // R on screen, in pixels (perspective: proj[1][1] = cot(fov/2))
    float r_px = u_radius * u_proj[1][1] * 0.5 * u_viewport.y / max(-p.z, 1e-4);
    float px_per_sample = PI * r_px * r_px / float(u_samples);
    float occ = 0.0;
    for (int i = 0; i < 64; ++i) {
        if (i >= u_samples) break;
        float rr = r_px * sqrt((float(i) + 0.5) / float(u_samples));
        float a = float(i) * GOLDEN + rot;
        vec2 off = rr * vec2(cos(a), sin(a));
        ivec2 qp = ivec2(gl_FragCoord.xy + off);
        if (any(lessThan(qp, ivec2(0))) || any(greaterThanEqual(qp, ivec2(u_viewport)))) continue;
        if (qp == px) continue;
        vec4 gq = texelFetch(t_pos, qp, 0);
        if (gq.w == 0.0) continue;
        vec3 v = gq.xyz - p;
        float d = length(v);
        if (d >= u_radius || d < 1e-5) continue;
        vec3 w = v / d;
        float cos_p = dot(n, w) - u_bias / d;
        if (cos_p <= 0.0) continue;
        vec3 nq = normalize(texelFetch(t_normal, qp, 0).xyz);
        float r;
        if (u_disk_radius_mode == 0) {
            // the surface area this sample stands for: its pixels' footprint at depth q.z,
            // tilted by the angle between the surface and the view ray
            float foot = 2.0 * (-gq.z) / (u_proj[1][1] * u_viewport.y);
            float tilt = max(abs(dot(nq, normalize(-gq.xyz))), 0.2);
            r = u_disk_radius * sqrt(px_per_sample * foot * foot / tilt / PI);
        } else {
            r = u_disk_radius;
        }
        float facing = (u_shape == 1 || u_orientation == 0) ? 1.0 : max(dot(nq, -w), 0.0);
        float omega;
        if (u_coverage == 0) {
            omega = PI * r * r * facing / (d * d);
        } else if (u_shape == 1) {
            float s = min(r / d, 1.0);
            omega = 2.0 * PI * (1.0 - sqrt(1.0 - s * s));
        } else {
            float re2 = r * r * facing;
            omega = 2.0 * PI * (1.0 - d / sqrt(d * d + re2));
        }
        occ += omega * cos_p / PI;
    }
    f_ao = vec4(finish(1.0 - occ), 0.0, 0.0, 1.0);
}
