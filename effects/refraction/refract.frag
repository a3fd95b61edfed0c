#version 410 core
// Pass 2: front faces. Entry refraction, exit point by search, exit refraction, environment
// lookups mixed with Schlick's Fresnel, Beer-Lambert absorption; debug views (u_show).
#include "refract.glsl"
layout(early_fragment_tests) in;

centroid in vec3 v_world;
centroid in vec3 v_normal;
centroid in float v_thickness;

uniform vec3 u_eye_world;
uniform mat4 u_view;
uniform vec2 u_resolution;
uniform float u_ior;
uniform float u_dispersion_spread;
uniform bool u_fresnel;
uniform vec3 u_absorb_color;
uniform float u_density;
#ifdef VIEWS
uniform int u_show;            // final, exit points, exit normals, path length, error, exit dir.
uniform float u_error_scale;   // degrees shown as full heat in the error view
uniform sampler2D t_reference; // error view: exact exit directions (xyz), a = 1 where valid
#endif

out vec4 f_color;

vec3 transmitted(Exit e, vec3 r1) {
    vec3 d = (e.tir && u_tir == 1) ? r1 : e.dir;
    vec3 tint = pow(max(u_absorb_color, vec3(1e-6)), vec3(u_density * e.len));
    return texture(t_env, d).rgb * tint;
}

vec3 heat(float x) {  // 0 black -> red -> yellow -> white at 1
    x = clamp(x, 0.0, 1.0);
    return clamp(vec3(3.0 * x, 3.0 * x - 1.0, 3.0 * x - 2.0), 0.0, 1.0);
}

void main() {
    vec3 v = normalize(v_world - u_eye_world);
    vec3 n1 = normalize(v_normal);
    if (dot(n1, v) > 0.0) n1 = -n1;
    vec2 uv = gl_FragCoord.xy / u_resolution;
    // d_V: front to back along the view ray (view depths over the ray's share of the axis)
    vec3 fwd = -vec3(u_view[0][2], u_view[1][2], u_view[2][2]);
    float z_front = -(u_view * vec4(v_world, 1.0)).z;
    float z_back = texture(t_back, uv).a;
    float d_v = max(z_back - z_front, 0.0) / max(dot(v, fwd), 1e-4);
    float d_n = v_thickness;

    vec3 r1 = reflect(v, n1);
    float f = u_fresnel ? schlick(dot(-v, n1), u_ior) : 0.0;
    Exit e = refract_through(v_world, v, n1, u_ior, d_v, d_n);
    if (e.tir && u_tir == 1) f = 1.0;
#ifdef DISPERSION
    Exit er = refract_through(v_world, v, n1, u_ior - u_dispersion_spread, d_v, d_n);
    Exit eb = refract_through(v_world, v, n1, u_ior + u_dispersion_spread, d_v, d_n);
    vec3 refr = vec3(transmitted(er, r1).r, transmitted(e, r1).g, transmitted(eb, r1).b);
#else
    vec3 refr = transmitted(e, r1);
#endif
    vec3 c = mix(refr, texture(t_env, r1).rgb, f);

#ifdef VIEWS
    // the debug views: a compile-time variant (llvmpipe would run this for every final pixel)
    if (u_show == 1) c = e.p2 / (2.0 * u_mesh_radius) + 0.5;
    else if (u_show == 2) c = e.n2 * 0.5 + 0.5;
    else if (u_show == 3) c = heat(e.len / (2.0 * u_mesh_radius));
    else if (u_show == 4) {
        vec4 ref = texture(t_reference, uv);
        if (ref.a < 0.5) c = vec3(0.15, 0.0, 0.25);     // exact ray: TIR or no exit (purple)
        else if (e.tir) c = vec3(0.1, 0.35, 1.0);       // TIR here only, a wrong exit (blue)
        else c = heat(degrees(acos(clamp(dot(normalize(ref.xyz), e.dir), -1.0, 1.0)))
                      / u_error_scale);
    } else if (u_show == 5) c = e.dir;  // raw, for the tests (linear output holds negatives)
#endif
    f_color = vec4(c, 1.0);
}
