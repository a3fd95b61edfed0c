#version 410 core
// The shells: alpha from the 3D strand texture (object space), lit as strands (Kajiya-Kay). The
// skin (fur_skin.frag) and the fins (fur_fin.frag) have fragment shaders of their own: llvmpipe
// compiles again every program whose source text changed, so one file per program makes an edit
// of one surface rebuild that program alone (an edit of fur_shade.glsl still builds all three).
#include "fur_shade.glsl"

in vec3 v_root;
in vec3 v_world;
in vec3 v_normal;
in vec3 v_dir;
// per shell: the height, its self-shadowing and root-to-tip colour (fur_shell.vert)
flat in float v_h;
flat in float v_occlusion;
flat in vec3 v_h_color;
uniform sampler3D t_strands;

uniform vec3 u_eye_world;
uniform float u_opacity;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 l = normalize(u_light_dir);
    vec3 uvw = v_root * (u_strands / float(FUR_TILE_CELLS));
    const ivec3 size = ivec3(FUR_STRAND_SIZE);
    // mip level from the *shorter* footprint axis: the usual longer one blurs the strands away
    // on shells seen at grazing angles (near the silhouette), where a ray crosses many shells
    vec3 dx = dFdx(uvw) * vec3(size), dy = dFdy(uvw) * vec3(size);
    float lod = max(0.5 * log2(max(min(dot(dx, dx), dot(dy, dy)), 1e-8)), 0.0);
    float profile = textureLod(t_strands, uvw, lod).r;
    vec4 cell = texelFetch(t_strands, min(ivec3(floor(fract(uvw) * vec3(size))), size - 1), 0);
    float a = fur_coverage(profile, cell, v_h);
    a *= u_opacity;
    if (a <= 0.0) discard;
    vec3 v = normalize(u_eye_world - v_world);
    vec3 c = fur_shade(fur_albedo(v_root, v_h_color, cell.a), n, normalize(v_dir), l, v,
                       v_occlusion);
    frag_color = vec4(c, a);
}
