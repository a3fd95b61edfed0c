#version 410 core
// The lecture's shrinking triangles: every triangle scaled about its centroid by s,
// p' = c + s (p - c), so the centroid stays and the area scales by s^2. Optionally animated,
// coloured per face. SP_CAPTURE: the shrunk corners (object space) for transform feedback.
#include "adjacency.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

in vec3 v_object[];
in vec3 v_object_normal[];

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform float u_time;
uniform float u_shrink;      // s at rest
uniform int u_animate;
uniform float u_speed;       // cycles per second
uniform float u_min_shrink;  // the animation swings s between this and u_shrink

#ifdef SP_CAPTURE
out vec3 cap_pos;
flat out int cap_prim;
#else
out vec3 g_world;
flat out vec3 g_normal;
out vec3 g_object_normal;
flat out int g_face;
#endif

// The shrink factor at time t (a smooth back-and-forth when animated).
float shrink_factor() {
    if (u_animate == 0) return u_shrink;
    float w = 0.5 + 0.5 * cos(6.28318530718 * u_speed * u_time);
    return mix(u_min_shrink, u_shrink, w);
}

void main() {
    float s = shrink_factor();
    vec3 c = (v_object[0] + v_object[1] + v_object[2]) / 3.0;
    vec3 n = sp_unit_normal(v_object[0], v_object[1], v_object[2]);
    for (int i = 0; i < 3; ++i) {
        vec3 p = c + s * (v_object[i] - c);
#ifdef SP_CAPTURE
        cap_pos = p;
        cap_prim = gl_PrimitiveIDIn;
#else
        g_world = (u_model * vec4(p, 1.0)).xyz;
        g_normal = u_normal_matrix * n;
        g_object_normal = v_object_normal[i];
        g_face = gl_PrimitiveIDIn;
#endif
        gl_Position = u_mvp * vec4(p, 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
