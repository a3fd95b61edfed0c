#ifndef SP_PRISM_GLSL
#define SP_PRISM_GLSL
// The prism over one triangle (p_i, n_i, uv_i) with height scale H, in prism coordinates
// c = (b1, b2, t): barycentrics of corners 1 and 2 and the height fraction t in [0, 1].
//   F(b, t) = P(b) + t H N(b),  P(b) = p0 + b1 e1 + b2 e2,  N(b) = n0 + b1 dn1 + b2 dn2
// (vertex normals interpolated, not renormalised: so the prism's top is the triangle of the
// offset corners p_i + H n_i, shared exactly with the neighbours' prisms: no cracks).
// The triangle's data comes from t_faces (prisms.py's face_table), row-major by face.

#define PRISM_FACES_PER_ROW 512
#define PRISM_TEXELS 6

uniform sampler2D t_faces;

vec3 g_p0, g_e1, g_e2, g_n0, g_dn1, g_dn2;
vec2 g_uv0;
vec4 g_duv;   // (uv1 - uv0, uv2 - uv0)

void prism_load(int face) {
    ivec2 at = ivec2((face % PRISM_FACES_PER_ROW) * PRISM_TEXELS, face / PRISM_FACES_PER_ROW);
    vec4 a = texelFetch(t_faces, at, 0), b = texelFetch(t_faces, at + ivec2(1, 0), 0);
    vec4 c = texelFetch(t_faces, at + ivec2(2, 0), 0), d = texelFetch(t_faces, at + ivec2(3, 0), 0);
    vec4 e = texelFetch(t_faces, at + ivec2(4, 0), 0), f = texelFetch(t_faces, at + ivec2(5, 0), 0);
    g_p0 = a.xyz; g_e1 = b.xyz; g_e2 = c.xyz; g_n0 = d.xyz; g_dn1 = e.xyz; g_dn2 = f.xyz;
    g_uv0 = vec2(a.w, b.w);
    g_duv = vec4(c.w, d.w, e.w, f.w);
}

#endif
