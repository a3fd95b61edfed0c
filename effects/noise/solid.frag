#version 410 core
// The noise explorer on the mesh: the same value as the slice view (grey 0.5 + 0.5 n) as a
// solid texture of the object-space position, Lambert-lit.
#include "explorer.glsl"
#include "lighting.glsl"

uniform vec3 u_light_dir;
uniform float u_ambient;

in vec3 v_world;
in vec3 v_normal;
in vec3 v_object;
out vec4 f_color;

void main() {
    float n = explorer_value(v_object);
    vec3 nrm = normalize(v_normal);
    if (!gl_FrontFacing) nrm = -nrm;
    float lit = lambert(nrm, normalize(u_light_dir), u_ambient);
    f_color = vec4(vec3(0.5 + 0.5 * n) * lit, 1.0);
}
