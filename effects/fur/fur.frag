#version 410 core
// The fur's surfaces: FUR_BASE the opaque skin, FUR_FIN a fin, otherwise a shell. Shells and
// fins take their alpha from a strand texture (3D in object space for shells, along the edge
// for fins) and are lit as strands (Kajiya-Kay); the skin is darkened like the roots.
#include "fur_shade.glsl"
#include "lighting.glsl"

in vec3 v_root;
in vec3 v_world;
in vec3 v_normal;
in vec3 v_dir;
#ifdef FUR_FIN
in float v_h;
in float v_u;
in float v_fade;
uniform sampler2D t_fin;   // (_, id, length, tint) per strand along u, profile in r
uniform float u_fin_strength;
#else
// per shell (the skin is h = 0): the height, its self-shadowing and root-to-tip colour
flat in float v_h;
flat in float v_occlusion;
flat in vec3 v_h_color;
uniform sampler3D t_strands;
#endif

uniform vec3 u_eye_world;
uniform float u_opacity;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 l = normalize(u_light_dir);
#ifdef FUR_BASE
    if (!gl_FrontFacing) n = -n;  // open meshes (the bunny): the inside is skin too
    vec3 c = fur_albedo(v_root, v_h_color, 0.5) * u_light_color * lambert(n, l, u_ambient);
    frag_color = vec4(c * v_occlusion, 1.0);
#else
#ifdef FUR_FIN
    float profile = texture(t_fin, vec2(v_u, 0.5)).r;
    int width = textureSize(t_fin, 0).x;
    vec4 cell = texelFetch(t_fin, ivec2(min(int(fract(v_u) * float(width)), width - 1), 0), 0);
    float a = fur_coverage(profile, cell, v_h) * v_fade * u_fin_strength;
#else
    vec3 uvw = v_root * (u_strands / float(FUR_TILE_CELLS));
    const ivec3 size = ivec3(FUR_STRAND_SIZE);
    // mip level from the *shorter* footprint axis: the usual longer one blurs the strands away
    // on shells seen at grazing angles (near the silhouette), where a ray crosses many shells
    vec3 dx = dFdx(uvw) * vec3(size), dy = dFdy(uvw) * vec3(size);
    float lod = max(0.5 * log2(max(min(dot(dx, dx), dot(dy, dy)), 1e-8)), 0.0);
    float profile = textureLod(t_strands, uvw, lod).r;
    vec4 cell = texelFetch(t_strands, min(ivec3(floor(fract(uvw) * vec3(size))), size - 1), 0);
    float a = fur_coverage(profile, cell, v_h);
#endif
    a *= u_opacity;
    if (a <= 0.0) discard;
    vec3 v = normalize(u_eye_world - v_world);
#ifdef FUR_FIN
    vec3 c = fur_shade(fur_albedo(v_root, fur_h_color(v_h), cell.a), n, normalize(v_dir), l, v,
                       fur_occlusion(v_h));
#else
    vec3 c = fur_shade(fur_albedo(v_root, v_h_color, cell.a), n, normalize(v_dir), l, v,
                       v_occlusion);
#endif
    frag_color = vec4(c, a);
#endif
}
