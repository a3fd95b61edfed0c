#version 410 core
// The lecture's wood: g = rings * r + a * noise(p);  grain = g - int(g)  (fract), where r is the
// distance from the trunk axis; the grain profile mixes light (early) and dark (late) wood,
// fine fibres run along the axis. A solid texture of the object-space position, Phong lit.
#include "fbm.glsl"
#include "phong.glsl"

uniform int u_axis;              // trunk axis: 0 x, 1 y, 2 z
uniform vec2 u_center;           // where the trunk axis crosses the other two coordinates
uniform float u_ring_count;      // rings per object unit of radius
uniform float u_grain_amount;    // a: ring distortion, in rings
uniform float u_grain_frequency;
uniform int u_octaves;
uniform int u_noise_type;
uniform float u_ring_sharpness;  // exponent of the early->late wood profile
uniform float u_fiber;           // strength of the fibres along the axis
uniform vec3 u_light_wood;       // linear
uniform vec3 u_dark_wood;
uniform int u_lighting;          // 0 lit, 1 unlit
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

void main() {
    // trunk frame: a = along the axis, (u, w) across it
    vec3 p = v_object;
    vec3 q = u_axis == 0 ? p.yzx : (u_axis == 1 ? p.zxy : p.xyz);   // q.z = along the axis
    vec2 d = q.xy - u_center;
    float r = length(d);
    float distortion = u_grain_amount != 0.0
        ? u_grain_amount * fbm(p * u_grain_frequency, u_noise_type, u_octaves) : 0.0;
    float g = u_ring_count * r + distortion;
    float grain = g - floor(g);                       // g - int(g) for g >= 0
    float late = pow(grain, u_ring_sharpness);        // 0 early (light) -> 1 late (dark) wood
    late *= 1.0 - smoothstep(0.93, 1.0, grain);       // soft return to the next ring
    vec3 albedo = mix(u_light_wood, u_dark_wood, late);
    if (u_fiber > 0.0) {
        // fibres: noise stretched along the axis (fine across it)
        vec3 f = vec3(d * 60.0, q.z * 2.0);
        albedo *= 1.0 - u_fiber * (0.5 + 0.5 * gradient_noise(f, 1));
    }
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
