#version 410 core
// Hedgehog plot: one line along the normal per vertex (points in) or per face centre
// (triangles in, SP_FACES), every u_every-th primitive. Lines are screen-space quads.
// SP_CAPTURE: one point per line carrying both endpoints (object space), for the tests.
#ifdef SP_FACES
layout(triangles) in;
#else
layout(points) in;
#endif
#ifdef SP_CAPTURE
layout(points, max_vertices = 1) out;
out vec3 cap_a;
out vec3 cap_b;
flat out int cap_prim;
#else
layout(triangle_strip, max_vertices = 4) out;
#include "gs_lines.glsl"
out vec3 g_color;
#endif
#include "adjacency.glsl"

in vec3 v_object[];
in vec3 v_object_normal[];

uniform mat4 u_mvp;
uniform vec2 u_resolution;
uniform float u_mesh_radius;
uniform float u_length;
uniform int u_length_unit;  // 0 object units, 1 fraction of the mesh's bounding radius
uniform int u_every;
uniform vec3 u_vertex_color;
uniform vec3 u_face_color;
#ifndef SP_CAPTURE
uniform float u_thickness;
uniform int u_color_mode;   // 0 by direction, 1 fixed, 2 face/vertex normal agreement (faces)
vec3 s_color;
void sp_line_outputs() { g_color = s_color; }
#endif

void main() {
    if (gl_PrimitiveIDIn % max(u_every, 1) != 0) return;
    float len = u_length_unit == 1 ? u_length * u_mesh_radius : u_length;
#ifdef SP_FACES
    vec3 p = (v_object[0] + v_object[1] + v_object[2]) / 3.0;
    vec3 n = sp_unit_normal(v_object[0], v_object[1], v_object[2]);
    vec3 fixed_color = u_face_color;
    // do the vertex normals agree with the winding? (bad normals on scans show up red)
    vec3 vn = v_object_normal[0] + v_object_normal[1] + v_object_normal[2];
    float agree = dot(vn, vn) > 0.0 ? dot(n, normalize(vn)) : -1.0;
#else
    vec3 p = v_object[0];
    vec3 m = v_object_normal[0];
    vec3 n = dot(m, m) > 0.0 ? normalize(m) : vec3(0.0);
    vec3 fixed_color = u_vertex_color;
    float agree = 1.0;
#endif
    vec3 q = p + len * n;
#ifdef SP_CAPTURE
    cap_a = p;
    cap_b = q;
    cap_prim = gl_PrimitiveIDIn;
    EmitVertex();
    EndPrimitive();
#else
    if (u_color_mode == 0) s_color = pow(0.5 * n + 0.5, vec3(2.2));
    else if (u_color_mode == 1) s_color = fixed_color;
    else s_color = agree > 0.5 ? fixed_color : agree > 0.0 ? vec3(1.0, 0.6, 0.0) : vec3(1.0, 0.0, 0.0);
    sp_emit_line(u_mvp * vec4(p, 1.0), u_mvp * vec4(q, 1.0), u_thickness, u_resolution);
#endif
}
