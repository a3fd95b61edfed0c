#version 410 core
// The lecture's marble: v = sin(2 pi f x + A turbulence(p)) through a three-colour ramp, a solid
// texture of the object-space position, Phong lit.
#include "fbm.glsl"
#include "phong.glsl"

uniform int u_axis;               // 0 x, 1 y, 2 z: the direction across the stripes
uniform float u_stripe_frequency; // f: stripes per object unit
uniform float u_turbulence;       // A: phase disturbance in radians
uniform float u_noise_frequency;
uniform int u_noise_type;
uniform int u_octaves;
uniform float u_vein_sharpness;
uniform vec3 u_color_base;        // linear
uniform vec3 u_color_mid;
uniform vec3 u_color_vein;
uniform int u_lighting;           // 0 lit, 1 unlit
uniform float u_specular;
uniform float u_shininess;
uniform vec3 u_eye_world;
uniform vec3 u_light_dir;
uniform vec3 u_light_color;
uniform float u_ambient;

in vec3 v_world;
in vec3 v_normal;
in vec3 v_object;
out vec4 f_color;

vec3 marble_ramp(float t) {
    vec3 c = mix(u_color_base, u_color_mid, smoothstep(0.0, 0.6, t));
    return mix(c, u_color_vein, smoothstep(0.6, 1.0, t));
}

void main() {
    float x = v_object[u_axis];
    float turb = u_turbulence != 0.0
        ? turbulence(v_object * u_noise_frequency, u_noise_type, u_octaves) : 0.0;
    float s = sin(6.28318530718 * u_stripe_frequency * x + u_turbulence * turb);
    // veins where s is near 1: the sharpness exponent thins them
    float t = pow(0.5 + 0.5 * s, u_vein_sharpness);
    vec3 albedo = marble_ramp(t);
    if (u_lighting == 1) {
        f_color = vec4(albedo, 1.0);
        return;
    }
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    vec3 c = phong_shade(albedo, n, normalize(u_light_dir), normalize(u_eye_world - v_world),
                         u_light_color, u_ambient, u_specular, u_shininess);
    f_color = vec4(c, 1.0);
}
