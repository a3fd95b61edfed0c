#ifndef FUR_SHADE_GLSL
#define FUR_SHADE_GLSL
// Fragment side of the fur: whether a strand covers a point at height h, and how strands are lit.
// Defines from effect.py: FUR_TILE_CELLS (strand cells per tile of t_strands), FUR_STRAND_SIZE
// (its texels per axis), FUR_FIN_STRANDS.
#include "fur.glsl"

// --- whether a strand covers the point -------------------------------------------------------
uniform float u_density;     // share of strands kept
uniform float u_thickness;   // strand radius at the root, share of its cell

// Alpha of a strand texel: `profile` = 1 - d / R (filtered), `cell` = (_, id, length, tint) of
// the strand owning the texel (fetched). The strand grows if the density cut keeps it
// (id < density) and it is longer than h; it covers where the profile exceeds
// 1 - t (1 - (h / length)^2), so its radius shrinks to zero at its tip
// (fur_textures.strand_coverage on the CPU). Antialiased symmetrically: alpha 0.5 at the edge.
float fur_coverage(float profile, vec4 cell, float h) {
    float w = max(0.5 * fwidth(profile), 1e-3);  // before any branch: derivatives stay defined
    float r = h / max(cell.b, 1e-3);
    float thr = 1.0 - u_thickness * (1.0 - r * r);
    float a = smoothstep(thr - w, thr + w, profile);
    return (cell.g < u_density && r < 1.0) ? a : 0.0;
}

// --- lighting ----------------------------------------------------------------------------------
uniform sampler3D t_hair_color;  // colour pattern on [-1,1]^3 (linear)
uniform float u_color_variation;
uniform float u_highlight;
uniform float u_shininess;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;

vec3 fur_albedo(vec3 root, vec3 h_color, float tint) {
    vec3 pattern = textureLod(t_hair_color, fur_field_uvw(root), 0.0).rgb;
    vec3 c = h_color * mix(vec3(1.0), pattern, u_color_variation);
    return c * (1.0 + 0.4 * u_color_variation * (tint - 0.5));
}

// Kajiya-Kay: a strand (unit tangent t) reflects diffusely by sin(t, l) and specularly into the
// cone around t mirroring l (cos of the angle to that cone: sin_tl sin_tv - cos_tl cos_tv);
// `facing` keeps the side of the body turned away from the light dark.
vec3 fur_shade(vec3 albedo, vec3 n, vec3 t, vec3 l, vec3 v, float occlusion) {
    float tl = dot(t, l);
    float tv = dot(t, v);
    float sin_tl = sqrt(max(1.0 - tl * tl, 0.0));
    float sin_tv = sqrt(max(1.0 - tv * tv, 0.0));
    float nl = dot(n, l);
    float diffuse = sin_tl * smoothstep(-0.3, 0.5, nl);
    // direct light reaches deep strands even less than diffuse light: the highlight is shadowed
    // twice (otherwise the roots on the silhouette, lit edge-on, glow)
    float spec = pow(max(sin_tl * sin_tv - tl * tv, 0.0), u_shininess) * smoothstep(0.0, 0.4, nl)
               * occlusion;
    vec3 lit = albedo * (u_ambient + (1.0 - u_ambient) * diffuse)
             + u_highlight * spec * mix(vec3(1.0), albedo, 0.4);
    return lit * u_light_color * occlusion;
}

#endif
