#ifndef SP_ADJACENCY_GLSL
#define SP_ADJACENCY_GLSL
// GL_TRIANGLES_ADJACENCY helpers for geometry shaders (layout and boundary convention:
// app/topology.py). Per face gl_in[0], [2], [4] are the corners v0 v1 v2 and gl_in[1], [3], [5]
// the neighbours' vertices opposite edges (v0,v1), (v1,v2), (v2,v0). Positions are object space.
//
// Edge k (0..2) runs from corner sp_edge_start(k) to sp_edge_end(k); the neighbour across it is
// the triangle (end, start, adj), so with consistent CCW winding its normal is
// cross(p[start] - p[end], p[adj] - p[end]).  An open edge repeats the face's own opposite
// vertex (adj index == opp index): compare the integer vertex ids, never positions.

const int SP_EDGE_NONE = 0;
const int SP_EDGE_SILHOUETTE = 1;
const int SP_EDGE_CREASE = 2;
const int SP_EDGE_BOUNDARY = 3;

int sp_edge_start(int k) { return 2 * k; }
int sp_edge_adj(int k) { return 2 * k + 1; }
int sp_edge_end(int k) { return (2 * k + 2) % 6; }
int sp_edge_opp(int k) { return (2 * k + 4) % 6; }

// Unit normal of the CCW triangle (a, b, c); zero for a degenerate one (like topology.face_normals).
vec3 sp_unit_normal(vec3 a, vec3 b, vec3 c) {
    vec3 n = cross(b - a, c - a);
    float len = length(n);
    return len > 0.0 ? n / len : vec3(0.0);
}

vec3 sp_face_normal(vec3 p[6]) { return sp_unit_normal(p[0], p[2], p[4]); }

vec3 sp_neighbour_normal(vec3 p[6], int k) {
    return sp_unit_normal(p[sp_edge_end(k)], p[sp_edge_start(k)], p[sp_edge_adj(k)]);
}

bool sp_edge_open(int id[6], int k) { return id[sp_edge_adj(k)] == id[sp_edge_opp(k)]; }

// Signed distance of the eye from the plane of a face through p with unit normal n:
// > 0 front-facing, < 0 back-facing (the e.n test with e the eye vector from the edge).
float sp_facing(vec3 eye, vec3 p, vec3 n) { return dot(eye - p, n); }

// Strict lexicographic order of positions: of the two faces on an edge, which traverse it in
// opposite directions, exactly one sees start < end (welded positions are bit-identical).
bool sp_pos_less(vec3 a, vec3 b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

// The kind of edge k that *this* face emits, or SP_EDGE_NONE (not an edge of interest, or the
// neighbour emits it), so every edge is emitted exactly once:
// * silhouette: one face front-facing (s > -tol), the other back-facing (s < tol), tol >= 0
//   thickening the band; emitted by the face that is the front one, ties (both qualify,
//   only within tol) broken by position order;
// * crease (when crease_cos > -1): the normals' angle is larger than acos(crease_cos), emitted
//   by the position-order owner unless the edge is a silhouette;
// * boundary (when boundaries): an open edge, emitted by its only face; open edges are
//   otherwise never silhouettes (the fake neighbour is the reversed face itself).
int sp_classify_edge(vec3 p[6], int id[6], int k, vec3 n, vec3 eye, float tol,
                     float crease_cos, bool boundaries) {
    if (sp_edge_open(id, k)) return boundaries ? SP_EDGE_BOUNDARY : SP_EDGE_NONE;
    vec3 a = p[sp_edge_start(k)];
    vec3 na = sp_neighbour_normal(p, k);
    float sa = sp_facing(eye, a, na);
    float s_self = sp_facing(eye, a, n);  // the face's own plane through the same point
    bool mine = s_self > -tol && sa < tol;    // this face front, the neighbour back
    bool theirs = sa > -tol && s_self < tol;  // the other way round
    bool owner = sp_pos_less(a, p[sp_edge_end(k)]);
    if (mine && (!theirs || owner)) return SP_EDGE_SILHOUETTE;
    if (mine || theirs) return SP_EDGE_NONE;
    if (crease_cos > -1.0 && owner && dot(n, na) < crease_cos) return SP_EDGE_CREASE;
    return SP_EDGE_NONE;
}

#endif
