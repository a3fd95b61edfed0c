// Wyman-style two-interface refraction against a back-face depth/normal map (image space).
#ifndef REFRACT_GLSL
#define REFRACT_GLSL

uniform sampler2D t_back;      // rgb: back-face normal (world), a: view depth (0: none)
uniform samplerCube t_env;
uniform mat4 u_view_proj;
uniform float u_mesh_radius;
uniform int u_exit_search;     // 0 both (approximation brackets the search), 1 search, 2 approx.
uniform int u_iterations;
uniform int u_tir;             // 0 reflect inside, 1 fall back to the reflection ray

const int MAX_ITERATIONS = 16;

// > 0 while the point with clip coordinates c lies in front of the back faces seen through its
// pixel (inside the object), < 0 behind them or off the object (no back face there: depth 0).
// Clip coordinates are linear along a ray: c(t) = c1 + t * ct, one multiply-add a step.
float inside_clip(vec4 c) {
    vec2 uv = c.xy / c.w * 0.5 + 0.5;
    if (c.w <= 0.0 || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))))
        return -1.0;
    return texture(t_back, uv).a - c.w;
}

vec2 screen_uv(vec3 p) {
    vec4 c = u_view_proj * vec4(p, 1.0);
    return c.xy / c.w * 0.5 + 0.5;
}

// Wyman 2005: d~ = (theta_t / theta_i) d_V + (1 - theta_t / theta_i) d_N
float wyman_distance(vec3 v, vec3 n1, vec3 t1, float d_v, float d_n) {
    float theta_i = acos(clamp(dot(-v, n1), -1.0, 1.0));
    float theta_t = acos(clamp(dot(t1, -n1), -1.0, 1.0));
    float r = theta_i > 1e-4 ? theta_t / theta_i : 1.0 / 1.5;
    return r * d_v + (1.0 - r) * d_n;
}

// the distance along t1 from p1 to the back faces: bracket [A, B] and bisect (the lecture),
// starting from Wyman's approximation (mode 0), from [0, 2 r] (mode 1), or the approximation
// alone (mode 2); the last bracket is closed with one secant step
float exit_distance(vec3 p1, vec3 t1, float approx) {
    if (u_exit_search == 2) return approx;
    vec4 c1 = u_view_proj * vec4(p1, 1.0), ct = u_view_proj * vec4(t1, 0.0);
    float ta = 0.0, tb = 2.0 * u_mesh_radius;
    float fa = max(inside_clip(c1), 0.0), fb = inside_clip(c1 + ct * tb);
    if (u_exit_search == 0 && approx > 0.0 && approx < tb) {
        float fm = inside_clip(c1 + ct * approx);
        if (fm > 0.0) { ta = approx; fa = fm; } else { tb = approx; fb = fm; }
    }
    for (int i = 0; i < MAX_ITERATIONS; ++i) {
        if (i >= u_iterations) break;
        float tm = 0.5 * (ta + tb);
        float fm = inside_clip(c1 + ct * tm);
        if (fm > 0.0) { ta = tm; fa = fm; } else { tb = tm; fb = fm; }
    }
    float denom = fa - fb;
    return denom > 1e-7 ? ta + (tb - ta) * clamp(fa / denom, 0.0, 1.0) : 0.5 * (ta + tb);
}

struct Exit {
    vec3 p2;      // exit point
    vec3 n2;      // outward normal there
    vec3 dir;     // direction leaving the object (or reflected inside, see tir)
    float len;    // path length inside
    bool tir;     // total internal reflection at the exit
};

Exit refract_through(vec3 p1, vec3 v, vec3 n1, float ior, float d_v, float d_n) {
    Exit e;
    vec3 t1 = refract(v, n1, 1.0 / ior);
    float approx = wyman_distance(v, n1, t1, d_v, d_n);
    e.len = exit_distance(p1, t1, approx);
    e.p2 = p1 + t1 * e.len;
    vec3 n = texture(t_back, screen_uv(e.p2)).rgb;
    e.n2 = dot(n, n) > 1e-8 ? normalize(n) : t1;
    if (dot(e.n2, t1) < 0.0) e.n2 = -e.n2;   // the normal the ray leaves through
    vec3 t2 = refract(t1, -e.n2, ior);
    e.tir = dot(t2, t2) == 0.0;
    e.dir = e.tir ? reflect(t1, -e.n2) : t2;
    return e;
}

float schlick(float cos_i, float ior) {
    float r0 = (1.0 - ior) / (1.0 + ior);
    r0 *= r0;
    return r0 + (1.0 - r0) * pow(1.0 - clamp(cos_i, 0.0, 1.0), 5.0);
}
#endif
