#version 410 core
// Displacement mapping, fragment stage: ray-cast the height field inside this fragment's prism.
// The view ray enters the prism here, at prism coordinates c0 = (b1, b2, t). Its direction in
// prism coordinates is J^-1 d, J = dF/dc the Jacobian of the prism map F (prism.glsl) at the
// entry point (exact on a flat mesh, a first-order fit on a curved one). The ray is clipped to
// the prism in those coordinates (b1, b2, 1 - b1 - b2, t, 1 - t >= 0), searched linearly in
// u_steps steps for the first sample under the surface (t <= h), and the crossing is refined
// by u_refine bisections (relief mapping). A miss is discarded -- no colour, no depth; a hit
// writes its own depth, so displaced surfaces intersect correctly. The shading normal comes
// from the height field's gradient (central differences); SELF_SHADOW marches towards the light.
#extension GL_ARB_conservative_depth : enable
#include "heightfields.glsl"
#include "prism.glsl"
#include "phong.glsl"

// DISPLAY_VIEW (effect.py's VIEWS): 0 shaded (the wireframe view too: its lines are drawn over
// it), 2 heat map, 3 depth: white at the nearest a point can be, black a radius behind
#ifndef DISPLAY_VIEW
#define DISPLAY_VIEW 0
#endif
#define MAX_STEPS 256
#define MAX_REFINE 16

in vec3 g_coord;
flat in vec4 g_prism[PRISM_TEXELS];

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_eye_obj;
uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_dir_obj;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform float u_mesh_radius;
uniform float u_height_scale;
uniform int u_steps;
uniform int u_refine;
uniform vec3 u_low_color;        // albedo at h = 0 and h = 1 (linear)
uniform vec3 u_high_color;
uniform float u_specular;
uniform float u_shininess;
uniform float u_wall_margin;     // margin per unit of turn (effect.py)

out vec4 f_color;
// a hit lies on the ray beyond where it entered the prism: the written depth never is nearer
// than the rasterised one, so the early depth test may still reject hidden prism fragments
layout(depth_greater) out float gl_FragDepth;

vec3 prism_position(vec3 c) {
    vec3 n = g_n0 + c.x * g_dn1 + c.y * g_dn2;
    return g_p0 + c.x * g_e1 + c.y * g_e2 + c.z * u_height_scale * n;
}

float height_at(vec2 b) {
    vec2 uv = g_uv0 + b.x * g_duv.xy + b.y * g_duv.zw;
    return height_field(uv, g_p0 + b.x * g_e1 + b.y * g_e2);
}

// Distance along the prism-space ray c0 + s dc to where it leaves the prism; through_bottom
// tells whether that is the bottom (t = 0), which is solid: the last sample lands there.
float exit_distance(vec3 c0, vec3 dc, out bool through_bottom) {
    // On a curved mesh the first-order fit drifts from the real walls: search a margin past
    // them (the neighbour's search overlaps; the depth test keeps the nearer hit), grown with
    // how much the normals turn over the triangle relative to its size; 0 on a flat one.
    float turn = u_height_scale * max(length(g_dn1), length(g_dn2))
               / max(min(length(g_e1), length(g_e2)), 1e-8);
    // (+1e-4: an entry on an edge, up to rounding outside the next wall, is not an exit)
    float margin = min(u_wall_margin * turn, 0.1) + 1e-4;
    float g[5] = float[5](c0.x + margin, c0.y + margin, 1.0 - c0.x - c0.y + margin,
                          c0.z, 1.0 - c0.z);
    float dg[5] = float[5](dc.x, dc.y, -dc.x - dc.y, dc.z, -dc.z);
    float s = 1e6;
    through_bottom = false;
    for (int k = 0; k < 5; ++k) {
        if (dg[k] < 0.0) {
            float sk = max(g[k], 0.0) / -dg[k];
            if (sk < s) { s = sk; through_bottom = k == 3; }
        }
    }
    return s;
}

vec3 heat(float x) {  // blue -> cyan -> green -> yellow -> red
    x = clamp(x, 0.0, 1.0);
    return clamp(vec3(1.5 - abs(4.0 * x - 3.0), 1.5 - abs(4.0 * x - 2.0),
                      1.5 - abs(4.0 * x - 1.0)), 0.0, 1.0);
}

void main() {
    prism_load(g_prism);
    float H = u_height_scale;
    vec3 c0 = g_coord;
    vec3 c = vec3(c0.xy, 0.0);
    vec3 n_base = g_n0 + c0.x * g_dn1 + c0.y * g_dn2;
    mat3 J = mat3(g_e1 + c0.z * H * g_dn1, g_e2 + c0.z * H * g_dn2, H * n_base);
    int steps = clamp(u_steps, 1, MAX_STEPS);
    int used = 0;
    mat3 J_inv = mat3(1.0);
    vec3 dc = vec3(0.0);         // the ray in prism coordinates (none in a flat prism)
    bool through_bottom = false;
    int n = 1;
    float ds = 0.0;
    if (H > 0.0) {
        J_inv = inverse(J);
        vec3 d = normalize(prism_position(c0) - u_eye_obj);
        dc = J_inv * d;
        float s_exit = exit_distance(c0, dc, through_bottom);
        // the step count spans the height range (relief mapping): a prism the ray crosses
        // from top to bottom gets all of them, one it clips at a corner only its share
        n = clamp(int(ceil(s_exit * abs(dc.z) * float(steps))), 1, steps);
        ds = s_exit / float(n);
    }
    // llvmpipe's JIT compiles each call of height_at as a full inline copy of the field, and
    // runs a loop's iteration slower than the same code inline. A field costly to compile
    // (HEIGHT_FIELD_SHARED_SAMPLES: noise's fBm) takes the entry point's sample and the hit's
    // in the loops' call sites; a cheap one keeps them inline.
    // The linear search: i = 0 is the entry point c0 (at or under the surface there: entered
    // through a wall or the bottom; or a flat prism), 1..n the steps to the first sample under
    // the surface (t <= h).
    float below = -1.0, above = 0.0;
    float h0 = 0.0, h = 0.0;     // h at the entry, and at the hit
    int first = 0;
#if !HEIGHT_FIELD_SHARED_SAMPLES
    h0 = height_at(c0.xy);
    if (c0.z <= h0 || H <= 0.0) below = 0.0;
    first = below == 0.0 ? MAX_STEPS + 1 : 1;
#endif
    for (int i = first; i <= MAX_STEPS; ++i) {
        if (i > n) break;
        used = i;
        float s = float(i) * ds;
        vec3 ci = c0 + s * dc;
        // at the bottom up to rounding: a ray reaching it (h = 0 there) must not slip
        // through as a miss
        if (i == n && through_bottom) ci.z = 0.0;
        float hs = height_at(ci.xy);
        if (i == 0) h0 = hs;
        if (ci.z <= hs || H <= 0.0) { below = s; h = hs; break; }
        above = s;
    }
    if (below < 0.0) discard;
    vec3 wall = vec3(0.0);     // prism-space gradient of the wall the ray entered under the surface
    if (H > 0.0 && c0.z <= h0) {
        // the solid's side is what shows, lit with that face's normal (an entry through the
        // top at h = 1 is the surface itself: its gradient normal); just under the surface
        // the wall meets the neighbour's top at the same depth: keep the surface normal
        // there, or the shared edges would show as lines. (The nearest wall by comparisons:
        // an array indexed per pixel is slow in llvmpipe, to compile and to run.)
        float g = c0.x;
        vec3 grad = vec3(1.0, 0.0, 0.0);
        if (c0.y < g) { g = c0.y; grad = vec3(0.0, 1.0, 0.0); }
        if (1.0 - c0.x - c0.y < g) { g = 1.0 - c0.x - c0.y; grad = vec3(-1.0, -1.0, 0.0); }
        if (c0.z < g) { g = c0.z; grad = vec3(0.0, 0.0, 1.0); }
        if (1.0 - c0.z < g) grad = vec3(0.0);
        if (c0.z < h0 - 0.02) wall = grad;
    }
    if (below > 0.0) {
        // bisect the bracketing step; its middle is the hit (shared: the loop's last sample;
        // a hit at s = 0 is the linear search's last sample)
        int refine = clamp(u_refine, 0, MAX_REFINE);
        for (int r = 0; r <= MAX_REFINE; ++r) {
            float mid = 0.5 * (above + below);
#if !HEIGHT_FIELD_SHARED_SAMPLES
            if (r == refine) { below = mid; break; }
#endif
            vec3 cm = c0 + mid * dc;
            float hm = height_at(cm.xy);
            if (r == refine) { below = mid; h = hm; break; }
            if (cm.z <= hm) below = mid; else above = mid;
        }
    }
    if (H > 0.0) c = c0 + below * dc;
#if !HEIGHT_FIELD_SHARED_SAMPLES
    h = height_at(c.xy);
#endif
    vec3 q = prism_position(c);
    vec4 clip = u_mvp * vec4(q, 1.0);
    gl_FragDepth = 0.5 + 0.5 * clip.z / clip.w;

    // shading normal: the smooth base normal tilted by the height gradient over the triangle
    // (central differences; a loop of a constant count, which the compiler unrolls where the
    // field is small and keeps as one call site where it is not)
    const float EPS = 0.01;
    vec4 diffs;                  // h at c.xy + (EPS, 0), - (EPS, 0), + (0, EPS), - (0, EPS)
    for (int j = 0; j < 4; ++j) {
        float e = (j & 1) == 0 ? EPS : -EPS;
        diffs[j] = height_at(c.xy + (j < 2 ? vec2(e, 0.0) : vec2(0.0, e)));
    }
    float h1 = (diffs.x - diffs.y) / (2.0 * EPS);
    float h2 = (diffs.z - diffs.w) / (2.0 * EPS);
    vec3 nb = normalize(g_n0 + c.x * g_dn1 + c.y * g_dn2);
    vec3 t1 = g_e1 - dot(g_e1, nb) * nb + H * h1 * nb;
    vec3 t2 = g_e2 - dot(g_e2, nb) * nb + H * h2 * nb;
    vec3 n_obj = normalize(cross(t1, t2));
    if (dot(n_obj, nb) < 0.0) n_obj = -n_obj;   // triangles wound against their normals
    if (wall != vec3(0.0)) n_obj = -normalize(transpose(J_inv) * wall);   // outward
    vec3 nrm = normalize(u_normal_matrix * n_obj);
    vec3 world = (u_model * vec4(q, 1.0)).xyz;

#if DISPLAY_VIEW == 2
    f_color = vec4(heat(float(used) / float(steps)), 1.0);
#elif DISPLAY_VIEW == 3
    float r = u_mesh_radius + H;
    float near = length(u_eye_obj) - r;
    float x = 1.0 - clamp((length(q - u_eye_obj) - near) / r, 0.0, 1.0);
    f_color = vec4(vec3(pow(x, 2.2)), 1.0);   // grey steps even after the sRGB encoding
#else
    vec3 l = normalize(u_light_dir);
    float lit = 1.0;
#if SELF_SHADOW
    // march from the hit towards the light until the ray is above the prism's top
    vec3 dl = J_inv * normalize(u_light_dir_obj);
    if (H > 0.0 && dl.z > 0.0) {
        vec3 ch = vec3(c.xy, h);
        float len = (1.0 - h) / dl.z;
        int shadow_steps = max(steps / 2, 4);
        for (int i = 1; i <= MAX_STEPS; ++i) {
            if (i > shadow_steps) break;
            vec3 ci = ch + (float(i) / float(shadow_steps)) * len * dl;
            if (ci.z < height_at(ci.xy) - 0.01) { lit = 0.0; break; }
        }
    }
#endif
    vec3 albedo = mix(u_low_color, u_high_color, h);
    vec3 v = normalize(u_eye_world - world);
    vec3 col = albedo * u_light_color * (u_ambient + lit * (1.0 - u_ambient) * max(dot(nrm, l), 0.0))
             + lit * u_specular * phong_specular(nrm, l, v, u_shininess) * u_light_color;
    f_color = vec4(col, 1.0);
#endif
}
