#version 410 core
// Simple surface shading for multi-pass effects (the base pass under lines, hedgehogs...):
// u_surface_mode 0 Phong, 1 toon (banded diffuse + rim-free hard highlight), 2 flat (face
// normals from derivatives), 3 normals as colour, 4 unlit fill. Reads mesh.vert's outputs.
#include "lighting.glsl"

in vec3 v_world;
in vec3 v_normal;

uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform vec3 u_surface_color;
uniform int u_surface_mode;
uniform int u_toon_bands;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal);
    if (u_surface_mode == 2) n = normalize(cross(dFdx(v_world), dFdy(v_world)));
    vec3 v = normalize(u_eye_world - v_world);
    if (!gl_FrontFacing && u_surface_mode != 2) n = -n;  // open meshes: light the inside too
    vec3 l = normalize(u_light_dir);
    vec3 c;
    if (u_surface_mode == 3) {
        c = pow(0.5 * normalize(v_normal) + 0.5, vec3(2.2));
    } else if (u_surface_mode == 4) {
        c = u_surface_color;
    } else if (u_surface_mode == 1) {
        float bands = float(max(u_toon_bands, 1));
        float d = max(dot(n, l), 0.0);
        float q = floor(d * bands + 0.5) / bands;
        float spec = phong_specular(n, l, v, 48.0) > 0.5 ? 1.0 : 0.0;
        c = u_surface_color * u_light_color * (u_ambient + (1.0 - u_ambient) * q)
            + 0.35 * spec * u_light_color;
    } else {
        float spec = phong_specular(n, l, v, 32.0);
        c = u_surface_color * u_light_color * lambert(n, l, u_ambient) + 0.25 * spec * u_light_color;
    }
    frag_color = vec4(c, 1.0);
}
