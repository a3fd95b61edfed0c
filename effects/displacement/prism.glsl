#ifndef SP_PRISM_GLSL
#define SP_PRISM_GLSL
// The prism over one triangle (p_i, n_i, uv_i) with height scale H, in prism coordinates
// c = (b1, b2, t): barycentrics of corners 1 and 2 and the height fraction t in [0, 1].
//   F(b, t) = P(b) + t H N(b),  P(b) = p0 + b1 e1 + b2 e2,  N(b) = n0 + b1 dn1 + b2 dn2
// (vertex normals interpolated, not renormalised: so the prism's top is the triangle of the
// offset corners p_i + H n_i, shared exactly with the neighbours' prisms: no cracks).

// Texture coordinates when the mesh has none: each face projected along the axis its normal
// is closest to (box mapping), object units [-1, 1] -> [0, 1].
vec2 prism_fallback_uv(vec3 p, vec3 face_normal) {
    vec3 a = abs(face_normal);
    vec2 q = a.x >= a.y && a.x >= a.z ? p.zy : (a.y >= a.z ? p.xz : p.xy);
    return 0.5 * q + 0.5;
}

// Lexicographic order of two positions (picks the same diagonal of a side wall from both
// prisms that share it, whatever order their triangles list the edge in).
bool prism_less(vec3 a, vec3 b) {
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z < b.z;
}

#endif
