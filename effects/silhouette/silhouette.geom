#version 410 core
// Pass 2 of the silhouette effect: per face (with adjacency), emit the edges where a front- and
// a back-facing triangle meet (plus creases and open boundaries on request) as screen-space
// quads. Each edge is emitted by exactly one of its two faces (adjacency.glsl).
// u_contour = 1 (smooth): instead of those mesh edges, the zero set of the vertex-normal facing
// g = n_v.(eye - p_v), interpolated along the face's edges (Hertzmann & Zorin 2000): one segment
// per face whose corners disagree, from one crossing point to the other. A crossing is computed
// from its edge's two ends in position order, so the two faces on an edge get the same point
// and the segments join into unbroken curves; on a noisy scan these do not zigzag from face to
// face like the mesh edges do. Mesh-edge silhouettes remain on sharp edges (dihedral above the
// crease threshold), where vertex normals say nothing about the faces.
// SP_CAPTURE: instead of quads, one point per emitted edge with its vertex ids and kind, for
// transform feedback in the tests; the detection code is the same (mesh edges only).
#include "adjacency.glsl"

layout(triangles_adjacency) in;
#ifdef SP_CAPTURE
layout(points, max_vertices = 3) out;
flat out ivec4 cap_edge;  // start id, end id, kind, primitive id
#else
layout(triangle_strip, max_vertices = 16) out;
#include "gs_lines.glsl"
out vec3 g_color;
#endif

in vec3 v_object[];
in vec3 v_object_normal[];
flat in int v_id[];

uniform mat4 u_mvp;
uniform vec3 u_eye_obj;
uniform vec2 u_resolution;
uniform float u_tolerance;
uniform int u_creases;
uniform float u_crease_angle;  // degrees
uniform float u_crease_floor;  // degrees: the mesh's noise floor (effect.py), 0 when not set
uniform int u_boundaries;
uniform int u_contour;         // 0: mesh edges, 1: smooth (interpolated vertex normals)
#ifndef SP_CAPTURE
uniform vec3 u_line_color;
uniform vec3 u_crease_color;
uniform vec3 u_boundary_color;
uniform float u_thickness;     // pixels
uniform float u_depth_offset;  // object units towards the eye
uniform int u_mesh_contours;   // 0: no silhouettes here (outline=image draws them in image space)

vec3 s_color;
void sp_line_outputs() { g_color = s_color; }

// The face's segments (at most 3 mesh edges and 1 smooth contour) are collected first and
// emitted by one loop at the end, in the same order: llvmpipe then compiles one copy of the
// quad emission (sp_emit_line's clipping and four EmitVertex) instead of one per call site.
vec3 seg_a[4], seg_b[4], seg_c[4];
int nseg = 0;

void add_segment(vec3 a, vec3 b, vec3 color) {
    seg_a[nseg] = a;
    seg_b[nseg] = b;
    seg_c[nseg] = color;
    ++nseg;
}

void emit_segment(vec3 a, vec3 b) {
    a = sp_toward_eye(a, u_eye_obj, u_depth_offset);
    b = sp_toward_eye(b, u_eye_obj, u_depth_offset);
    sp_emit_line(u_mvp * vec4(a, 1.0), u_mvp * vec4(b, 1.0), u_thickness, u_resolution);
}

// g at a corner: the eye's signed distance from the vertex's tangent plane (> 0 facing it).
float smooth_facing(int i) {
    vec3 n = v_object_normal[i];
    float len = length(n);
    return len > 0.0 ? dot(u_eye_obj - v_object[i], n / len) : 0.0;
}
#endif

void main() {
    vec3 p[6];
    int id[6];
    for (int i = 0; i < 6; ++i) {
        p[i] = v_object[i];
        id[i] = v_id[i];
    }
    vec3 n = sp_face_normal(p);
    float threshold = max(u_crease_angle, u_crease_floor);
    float crease_cos = u_creases != 0 ? cos(radians(threshold)) : -2.0;
    bool smooth_contour = u_contour == 1;
#ifndef SP_CAPTURE
    float sharp_cos = cos(radians(threshold));
#endif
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
        if (u_mesh_contours == 0 && kind == SP_EDGE_SILHOUETTE) continue;
        // smooth contours replace the mesh-edge silhouettes, except on sharp edges
        if (smooth_contour && kind == SP_EDGE_SILHOUETTE
            && dot(n, sp_neighbour_normal(p, k)) >= sharp_cos) continue;
        add_segment(p[i0], p[i1], kind == SP_EDGE_SILHOUETTE ? u_line_color
                                  : kind == SP_EDGE_CREASE ? u_crease_color : u_boundary_color);
#endif
    }
#ifndef SP_CAPTURE
    if (smooth_contour && u_mesh_contours != 0) {
        // the zero crossings of g on the face's edges (0 or 2 of them: g > 0 against g <= 0)
        float g[3] = float[3](smooth_facing(0), smooth_facing(2), smooth_facing(4));
        vec3 c[3] = vec3[3](p[0], p[2], p[4]);
        vec3 x[2];
        int found = 0;
        for (int k = 0; k < 3; ++k) {
            int j = (k + 1) % 3;
            if ((g[k] > 0.0) == (g[j] > 0.0)) continue;
            // the same arithmetic on both faces of the edge: ends in position order
            bool fwd = sp_pos_less(c[k], c[j]);
            vec3 a = fwd ? c[k] : c[j], b = fwd ? c[j] : c[k];
            float ga = fwd ? g[k] : g[j], gb = fwd ? g[j] : g[k];
            if (found < 2) x[found] = mix(a, b, ga / (ga - gb));
            ++found;
        }
        if (found == 2) add_segment(x[0], x[1], u_line_color);
    }
    for (int i = 0; i < nseg; ++i) {
        s_color = seg_c[i];
        emit_segment(seg_a[i], seg_b[i]);
    }
#endif
}
