#version 410 core
// warped-noise on the mesh: the same noise of the object-space position as a Phong-lit solid
// texture (the polyline contraction acts on object x/y).
#include "warped.glsl"
#include "phong.glsl"

uniform int u_display;
uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;

in vec3 v_world;
in vec3 v_normal;
in vec3 v_object;
out vec4 f_color;

void main() {
    float n = warped_noise(v_object);
    vec3 albedo = u_display == 1 ? vec3(0.5 + 0.5 * n) : warped_ramp(n);
    vec3 nrm = normalize(v_normal);
    if (!gl_FrontFacing) nrm = -nrm;
    vec3 c = phong_shade(albedo, nrm, normalize(u_light_dir), normalize(u_eye_world - v_world),
                         u_light_color, u_ambient, 0.2, 24.0);
    f_color = vec4(c, 1.0);
}
