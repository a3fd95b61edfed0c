#version 410 core
// Displacement mapping, geometry stage: the prism over each triangle -- its bottom (the
// triangle), its top (the corners moved along their vertex normals by the height scale) and
// three side walls -- carrying the prism coordinates c = (b1, b2, t) of each corner (the
// fragment stage gets them interpolated at the ray's entry) and the triangle's row of the
// face table (prism.glsl), read here once per triangle and passed on flat, instead of by every
// fragment (six texel fetches each, a per-pixel gather in llvmpipe). Faces turned away from the
// eye are not emitted; the walls face outwards and the bottom faces into the mesh. 18 vertices
// x 31 components.
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

in vec3 v_object[];
in vec3 v_object_normal[];

uniform mat4 u_mvp;
uniform vec3 u_eye_obj;
uniform float u_height_scale;   // H, object units

#include "prism.glsl"

out vec3 g_coord;               // (b1, b2, t) of this point of the prism
flat out vec4 g_prism[6];   // the face table's PRISM_TEXELS texels of this triangle (a literal
                            // count: the output-budget test reads it)

const vec2 CORNER_B[3] = vec2[3](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.0, 1.0));

vec3 corner_p[6];               // 0..2 bottom, 3..5 top

bool faces_eye(vec3 a, vec3 b, vec3 c) {
    return dot(cross(b - a, c - a), u_eye_obj - a) > 0.0;
}

// Lexicographic order of two positions (picks the same diagonal of a side wall from both
// prisms that share it, whatever order their triangles list the edge in).
bool less_than(vec3 a, vec3 b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

void main() {
    vec3 face = cross(v_object[1] - v_object[0], v_object[2] - v_object[0]);
    if (dot(face, face) == 0.0) return;   // degenerate: no prism coordinates
    for (int i = 0; i < 3; ++i) {
        corner_p[i] = v_object[i];
        corner_p[i + 3] = v_object[i] + u_height_scale * v_object_normal[i];
    }
    // which of the five faces are emitted: the top (the triangle's winding: faces out), the
    // bottom (reversed: faces in) and the side walls over the edges i -> j, outward, whose
    // diagonal runs from the lexicographically smaller end's bottom to the other end's top,
    // the same in both prisms sharing the wall. A flat prism is its top.
    bool top = faces_eye(corner_p[3], corner_p[4], corner_p[5]);
    bool is_flat = u_height_scale <= 0.0;
    bool bottom = !is_flat && !faces_eye(corner_p[0], corner_p[1], corner_p[2]);
    bvec3 wall, lower;           // wall i emitted; its edge's first end the smaller
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3;
        vec3 a = corner_p[i], b = corner_p[j], at = corner_p[i + 3], bt = corner_p[j + 3];
        lower[i] = less_than(a, b);
        wall[i] = !is_flat && (lower[i] ? faces_eye(b, bt, a) || faces_eye(a, bt, at)
                                     : faces_eye(a, b, at) || faces_eye(at, b, bt));
    }
    // every vertex through one EmitVertex (llvmpipe compiles each call site as a copy of its
    // own: 30 of them were ~130 ms of the first draw): slots 0..2 the top, 3..5 the bottom,
    // 6 + 4 w .. 9 + 4 w wall w's strip, in the order they were always emitted
    vec4 table[PRISM_TEXELS];
    prism_fetch(gl_PrimitiveIDIn, table);
    for (int k = 0; k < 18; ++k) {
        int f = k < 3 ? 0 : k < 6 ? 1 : 2 + (k - 6) / 4;   // the face
        int v = k < 6 ? k % 3 : (k - 6) % 4;               // its vertex
        int w = max(f - 2, 0), i = w, j = (w + 1) % 3;
        bool on = f == 0 ? top : f == 1 ? bottom : wall[w];
        if (!on) continue;
        int corner;
        float t;
        if (f == 0) { corner = v; t = 1.0; }
        else if (f == 1) { corner = v == 0 ? 0 : v == 1 ? 2 : 1; t = 0.0; }
        else if (lower[w]) { corner = v < 2 ? j : i; t = (v & 1) == 1 ? 1.0 : 0.0; }
        else { corner = (v & 1) == 0 ? i : j; t = v < 2 ? 0.0 : 1.0; }
        g_coord = vec3(CORNER_B[corner], t);
        g_prism = table;
        gl_Position = u_mvp * vec4(corner_p[corner + (t > 0.5 ? 3 : 0)], 1.0);
        EmitVertex();
        if (v == (f < 2 ? 2 : 3)) EndPrimitive();
    }
}
