#version 410 core
// Pass 2 of the silhouette effect: per face (with adjacency), emit the edges where a front- and
// a back-facing triangle meet (plus creases and open boundaries on request) as screen-space
// quads. Each edge is emitted by exactly one of its two faces (adjacency.glsl).
// SP_CAPTURE: instead of quads, one point per emitted edge with its vertex ids and kind, for
// transform feedback in the tests; the detection code is the same.
#include "adjacency.glsl"

layout(triangles_adjacency) in;
#ifdef SP_CAPTURE
layout(points, max_vertices = 3) out;
flat out ivec4 cap_edge;  // start id, end id, kind, primitive id
#else
layout(triangle_strip, max_vertices = 12) out;
#include "gs_lines.glsl"
out vec3 g_color;
#endif

in vec3 v_object[];
flat in int v_id[];

uniform mat4 u_mvp;
uniform vec3 u_eye_obj;
uniform vec2 u_resolution;
uniform float u_tolerance;
uniform int u_creases;
uniform float u_crease_angle;  // degrees
uniform int u_boundaries;
#ifndef SP_CAPTURE
uniform vec3 u_line_color;
uniform vec3 u_crease_color;
uniform vec3 u_boundary_color;
uniform float u_thickness;     // pixels
uniform float u_depth_offset;  // object units towards the eye

vec3 s_color;
void sp_line_outputs() { g_color = s_color; }
#endif

void main() {
    vec3 p[6];
    int id[6];
    for (int i = 0; i < 6; ++i) {
        p[i] = v_object[i];
        id[i] = v_id[i];
    }
    vec3 n = sp_face_normal(p);
    float crease_cos = u_creases != 0 ? cos(radians(u_crease_angle)) : -2.0;
    for (int k = 0; k < 3; ++k) {
        int kind = sp_classify_edge(p, id, k, n, u_eye_obj, u_tolerance, crease_cos,
                                    u_boundaries != 0);
        if (kind == SP_EDGE_NONE) continue;
        int i0 = sp_edge_start(k), i1 = sp_edge_end(k);
#ifdef SP_CAPTURE
        cap_edge = ivec4(id[i0], id[i1], kind, gl_PrimitiveIDIn);
        EmitVertex();
        EndPrimitive();
#else
        s_color = kind == SP_EDGE_SILHOUETTE ? u_line_color
                : kind == SP_EDGE_CREASE ? u_crease_color : u_boundary_color;
        vec3 a = sp_toward_eye(p[i0], u_eye_obj, u_depth_offset);
        vec3 b = sp_toward_eye(p[i1], u_eye_obj, u_depth_offset);
        sp_emit_line(u_mvp * vec4(a, 1.0), u_mvp * vec4(b, 1.0), u_thickness, u_resolution);
#endif
    }
}
