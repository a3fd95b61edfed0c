#version 410 core
// Shrunk triangles, lit flat (face normal) or smooth (vertex normals), coloured per face.
#include "hash.glsl"
#include "lighting.glsl"

in vec3 g_world;
flat in vec3 g_normal;
in vec3 g_object_normal;
flat in int g_face;

uniform mat3 u_normal_matrix;
uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;
uniform int u_color_mode;  // 0 per face, 1 fixed, 2 normal as colour
uniform vec3 u_color;
uniform float u_color_variation;
uniform int u_smooth;

out vec4 frag_color;

void main() {
    vec3 n = normalize(u_smooth != 0 ? u_normal_matrix * g_object_normal : g_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 l = normalize(u_light_dir);
    vec3 v = normalize(u_eye_world - g_world);
    vec3 base = u_color;
    if (u_color_mode == 0) {
        vec3 r = hash_to_float(pcg3d(uvec3(uint(g_face), 7u, 11u)));
        // a random hue at full saturation (cosine palette), squared: roughly linear light
        vec3 hue = 0.5 + 0.5 * cos(6.28318530718 * (r.x + vec3(0.0, 0.333, 0.667)));
        base = mix(u_color, hue * hue * (0.6 + 0.4 * r.y), u_color_variation);
    } else if (u_color_mode == 2) {
        base = pow(0.5 * normalize(g_normal) + 0.5, vec3(2.2));
    }
    vec3 c = base * u_light_color * lambert(n, l, u_ambient)
        + 0.2 * phong_specular(n, l, v, 32.0) * u_light_color;
    frag_color = vec4(c, 1.0);
}
