#version 410 core
// Procedural bump mapping: a height field h(p) = A * simplex fBm(f p) over the object-space
// position, and the shading normal tilted by its analytic gradient (simplex_noise_grad) --
// n' = normalize(n - (grad h - (grad h . n) n)) -- then Phong lit. No geometry moves.
// The gradient is an object-space covector, so it goes to world space with the normal matrix.
#include "simplex_noise.glsl"
#include "phong.glsl"

uniform float u_amplitude;       // A: bump height in object units
uniform float u_frequency;       // f: noise lattice cells per object unit
uniform int u_octaves;
uniform float u_persistence;     // gain of successive octaves (lacunarity 2)
uniform int u_display;           // 0 shaded, 1 normals (0.5 + 0.5 n, world), 2 height
uniform vec3 u_base_color;       // linear
uniform float u_specular;
uniform float u_shininess;
uniform mat3 u_normal_matrix;
uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;

in vec3 v_world;
in vec3 v_normal;
in vec3 v_object;
out vec4 f_color;

#define BUMP_MAX_OCTAVES 8
const vec3 BUMP_SHIFT = vec3(19.19, 7.31, 13.73);   // fbm.glsl's octave shift

// (h / A, grad h / A) in object space: normalised fBm of simplex noise and its gradient
vec4 bump_height(vec3 p) {
    vec4 sum = vec4(0.0);
    float amp = 1.0, norm = 0.0, scale = u_frequency;
    vec3 q = p * u_frequency;
    for (int k = 0; k < BUMP_MAX_OCTAVES; ++k) {
        if (k >= u_octaves) break;
        vec4 n = simplex_noise_grad(q);
        sum += amp * vec4(n.x, n.yzw * scale);   // chain rule: d q / d p = scale
        norm += amp;
        amp *= u_persistence;
        q = q * 2.0 + BUMP_SHIFT;
        scale *= 2.0;
    }
    return norm > 0.0 ? sum / norm : sum;
}

void main() {
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec4 h = vec4(0.0);
    if (u_amplitude != 0.0) {
        h = bump_height(v_object);
        vec3 g = u_normal_matrix * (u_amplitude * h.yzw);
        n = normalize(n - (g - dot(g, n) * n));
    }
    if (u_display == 1) {
        f_color = vec4(0.5 + 0.5 * n, 1.0);
        return;
    }
    if (u_display == 2) {
        f_color = vec4(vec3(0.5 + 0.5 * h.x), 1.0);
        return;
    }
    vec3 c = phong_shade(u_base_color, n, normalize(u_light_dir),
                         normalize(u_eye_world - v_world), u_light_color, u_ambient,
                         u_specular, u_shininess);
    f_color = vec4(c, 1.0);
}
