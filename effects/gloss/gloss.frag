#version 410 core
// The lecture's gloss texture: Phong lighting whose specular coefficient r_s(u,v) comes from
// a texture on the surface:  L = (r_d cos(theta) + r_s(u,v) cos^p(phi)) * I_light.
#include "lighting.glsl"
#include "projection.glsl"

uniform sampler2D t_gloss_map;     // linear data: r_s in the red channel
uniform vec3 u_diffuse_color;      // linear
uniform float u_shininess;
uniform float u_specular_strength;
uniform vec3 u_gloss_light_dir;    // world space, towards the light
uniform vec3 u_light_color;
uniform float u_ambient;
uniform vec3 u_eye_world;
uniform float u_tiling;
uniform int u_show_map;

in vec3 v_world;
in vec3 v_normal;
in vec3 v_object;
in vec3 v_object_normal;
in vec2 v_uv;
out vec4 f_color;

// GLOSS_TRIPLANAR picks the lookup at compile time (effect.py chooses the program from the
// mapping parameter and the mesh): llvmpipe would run both sides of a branch on a uniform.
float gloss_coefficient() {
#if GLOSS_TRIPLANAR
    return triplanar(t_gloss_map, v_object, v_object_normal, 1.0 / u_tiling).r;
#else
    return texture(t_gloss_map, v_uv * u_tiling).r;
#endif
}

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;   // open meshes: light the inside too
    vec3 l = normalize(u_gloss_light_dir);
    vec3 v = normalize(u_eye_world - v_world);
    float r_s = gloss_coefficient();
    if (u_show_map == 1) { f_color = vec4(vec3(r_s), 1.0); return; }
    vec3 diffuse = u_diffuse_color * (u_ambient + (1.0 - u_ambient) * max(dot(n, l), 0.0));
    vec3 specular = vec3(u_specular_strength * r_s * phong_specular(n, l, v, u_shininess));
    f_color = vec4((diffuse + specular) * u_light_color, 1.0);
}
