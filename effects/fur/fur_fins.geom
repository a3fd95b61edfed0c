#version 410 core
// Fins: per face (with adjacency), a quad standing on each silhouette edge (this face front-
// facing, its neighbour back-facing: adjacency.glsl, the silhouette effect's test), extruded
// along the edge's vertex normals to the strand length and bent like the strands, in
// FUR_FIN_SEGMENTS rows. Faded by how edge-on the fin is seen.
// SP_CAPTURE: one point per fin with its edge's vertex ids, for transform feedback (tests).
#include "adjacency.glsl"
#include "fur.glsl"

#define FUR_FIN_SEGMENTS 4

layout(triangles_adjacency) in;
#ifdef SP_CAPTURE
layout(points, max_vertices = 3) out;
flat out ivec4 cap_edge;  // start id, end id, kind, primitive id
#else
layout(triangle_strip, max_vertices = 30) out;  // 3 edges x (FUR_FIN_SEGMENTS + 1) x 2
out vec3 v_root;
out vec3 v_world;
out vec3 v_normal;
out vec3 v_dir;
out float v_h;
out float v_u;
out float v_fade;
#endif

in vec3 v_object[];
in vec3 v_object_normal[];
flat in int v_id[];

uniform mat4 u_mvp;
uniform mat4 u_model;
uniform mat3 u_normal_matrix;
uniform vec3 u_eye_obj;

#ifndef SP_CAPTURE
void emit_fin(vec3 a, vec3 b, vec3 na, vec3 nb, float u0, float du, float fade) {
    // the comb, bend and length of each end's strand: once, not per row
    FurStrand sa = fur_strand_at(a, na), sb = fur_strand_at(b, nb);
    // rows from the root up, each row's vertex at a then at b (one EmitVertex: llvmpipe's JIT
    // compiles every call site in full)
    for (int i = 0; i < 2 * (FUR_FIN_SEGMENTS + 1); ++i) {
        float h = float(i / 2) / float(FUR_FIN_SEGMENTS);
        bool at_a = (i & 1) == 0;
        vec3 root = at_a ? a : b;
        vec3 n = at_a ? na : nb;
        vec3 dir;
        vec3 p = root + fur_strand_point(at_a ? sa : sb, h, dir);
        v_root = root;
        v_h = h;
        v_u = u0 + (at_a ? 0.0 : du);
        v_fade = fade;
        v_world = (u_model * vec4(p, 1.0)).xyz;
        v_normal = u_normal_matrix * n;
        v_dir = mat3(u_model) * dir;
        gl_Position = u_mvp * vec4(p, 1.0);
        EmitVertex();
    }
    EndPrimitive();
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
    for (int k = 0; k < 3; ++k) {
        if (sp_classify_edge(p, id, k, n, u_eye_obj, 0.0, -2.0, false) != SP_EDGE_SILHOUETTE)
            continue;
        int i0 = sp_edge_start(k), i1 = sp_edge_end(k);
#ifdef SP_CAPTURE
        cap_edge = ivec4(id[i0], id[i1], SP_EDGE_SILHOUETTE, gl_PrimitiveIDIn);
        EmitVertex();
        EndPrimitive();
#else
        vec3 a = p[i0], b = p[i1];
        vec3 na = normalize(v_object_normal[i0]), nb = normalize(v_object_normal[i1]);
        // fin plane normal: across the edge and the averaged normal; 1 when the fin faces the eye
        vec3 f = normalize(cross(b - a, na + nb));
        float facing = abs(dot(f, normalize(u_eye_obj - 0.5 * (a + b))));
        float fade = smoothstep(0.05, 0.6, facing);
        // fin texture: FUR_FIN_STRANDS strands per unit of u, as many per object unit as the shells
        float du = length(b - a) * u_strands / float(FUR_FIN_STRANDS);
        float u0 = fract(float(min(id[i0], id[i1])) * 0.618034);
        emit_fin(a, b, na, nb, u0, du, fade);
#endif
    }
}
