#version 410 core
// SSAO method 1: points in a normal-oriented hemisphere of radius R (a kernel denser near the
// receiver, rotated per pixel by a tiled noise texture), each tested against the G-buffer's
// depth; a range check fades occluders far outside R. A = 1 - occluded / samples.
#include "ssao_common.glsl"

uniform sampler2D t_kernel;   // u_samples x 1: hemisphere points (z up), |k| <= 1

in vec2 v_uv;
out vec4 f_ao;

void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    vec4 g = texelFetch(t_pos, px, 0);
    if (g.w == 0.0) { f_ao = vec4(1.0); return; }
    vec3 p = g.xyz;
    vec3 n = normalize(texelFetch(t_normal, px, 0).xyz);
    vec3 rnd = vec3(texelFetch(t_noise, px % 4, 0).xy * 2.0 - 1.0, 0.0);
    vec3 t = normalize(rnd - n * dot(rnd, n));
    if (any(isnan(t))) t = normalize(cross(n, vec3(0.0, 1.0, 0.1)));
    mat3 tbn = mat3(t, cross(n, t), n);
    float occ = 0.0;
    for (int i = 0; i < 64; ++i) {
        if (i >= u_samples) break;
        vec3 s = p + tbn * texelFetch(t_kernel, ivec2(i, 0), 0).xyz * u_radius;
        vec2 uv = project_uv(s);
        if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) continue;
        vec4 q = texelFetch(t_pos, ivec2(uv * u_viewport), 0);
        if (q.w == 0.0) continue;
        // the surface seen there is in front of the sample point: it occludes
        float range = smoothstep(0.0, 1.0, u_radius / max(abs(p.z - q.z), 1e-6));
        occ += (q.z >= s.z + u_bias ? 1.0 : 0.0) * range;
    }
    f_ao = vec4(finish(1.0 - occ / float(u_samples)), 0.0, 0.0, 1.0);
}
