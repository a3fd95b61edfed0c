#version 410 core
// Pass 2: headlight diffuse + rim = strength * (1 - n.v)^power, with the view direction v of
// each pixel reconstructed from the depth buffer (the host's depth.glsl).
#include "depth.glsl"
uniform sampler2D t_gbuf;
uniform sampler2D t_depth;
uniform vec3 u_base_color;
uniform vec3 u_rim_color;
uniform float u_rim_power;
uniform float u_rim_strength;
in vec2 v_uv;
out vec4 f_color;

void main() {
    vec4 g = texture(t_gbuf, v_uv);
    if (g.a < 0.5) discard;
    vec3 v = normalize(-view_position(v_uv, texture(t_depth, v_uv).r));  // towards the eye
    float ndv = clamp(dot(normalize(g.xyz), v), 0.0, 1.0);
    float rim = u_rim_strength * pow(1.0 - ndv, u_rim_power);
    f_color = vec4(u_base_color * ndv + u_rim_color * rim, 1.0);
}
