#version 410 core
// The skin under the fur (opaque), darkened like the roots: h = 0 (fur_shell.vert with FUR_BASE).
// A file of its own: see fur.frag.
#include "fur_shade.glsl"
#include "lighting.glsl"

in vec3 v_root;
in vec3 v_normal;
flat in float v_occlusion;
flat in vec3 v_h_color;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    vec3 l = normalize(u_light_dir);
    if (!gl_FrontFacing) n = -n;  // open meshes (the bunny): the inside is skin too
    vec3 c = fur_albedo(v_root, v_h_color, 0.5) * u_light_color * lambert(n, l, u_ambient);
    frag_color = vec4(c * v_occlusion, 1.0);
}
