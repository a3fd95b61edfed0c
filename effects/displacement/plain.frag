#version 410 core
// Displacement mapping's reference: the undisplaced mesh, Phong lit like the displaced one
// (the height-0 test and the benchmark's baseline). Reads mesh.vert's outputs.
#include "phong.glsl"

in vec3 v_world;
in vec3 v_normal;

uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform vec3 u_high_color;      // linear
uniform float u_specular;
uniform float u_shininess;

out vec4 f_color;

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 c = phong_shade(u_high_color, n, normalize(u_light_dir), normalize(u_eye_world - v_world),
                         u_light_color, u_ambient, u_specular, u_shininess);
    f_color = vec4(c, 1.0);
}
