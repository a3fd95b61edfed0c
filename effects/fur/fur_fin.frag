#version 410 core
// The fins (fur_fins.geom): alpha from the fin texture's strands along the edge, lit as strands
// like the shells (fur.frag). A file of its own: see there.
#include "fur_shade.glsl"

in vec3 v_root;
in vec3 v_world;
in vec3 v_normal;
in vec3 v_dir;
in float v_h;
in float v_u;
in float v_fade;
uniform sampler2D t_fin;   // (_, id, length, tint) per strand along u, profile in r
uniform float u_fin_strength;

uniform vec3 u_eye_world;
uniform float u_opacity;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 l = normalize(u_light_dir);
    float profile = texture(t_fin, vec2(v_u, 0.5)).r;
    int width = textureSize(t_fin, 0).x;
    vec4 cell = texelFetch(t_fin, ivec2(min(int(fract(v_u) * float(width)), width - 1), 0), 0);
    float a = fur_coverage(profile, cell, v_h) * v_fade * u_fin_strength;
    a *= u_opacity;
    if (a <= 0.0) discard;
    vec3 v = normalize(u_eye_world - v_world);
    vec3 c = fur_shade(fur_albedo(v_root, fur_h_color(v_h), cell.a), n, normalize(v_dir), l, v,
                       fur_occlusion(v_h));
    frag_color = vec4(c, a);
}
