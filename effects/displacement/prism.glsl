#ifndef SP_PRISM_GLSL
#define SP_PRISM_GLSL
// The prism over one triangle (p_i, n_i, uv_i) with height scale H, in prism coordinates
// c = (b1, b2, t): barycentrics of corners 1 and 2 and the height fraction t in [0, 1].
//   F(b, t) = P(b) + t H N(b),  P(b) = p0 + b1 e1 + b2 e2,  N(b) = n0 + b1 dn1 + b2 dn2
// (vertex normals interpolated, not renormalised: so the prism's top is the triangle of the
// offset corners p_i + H n_i, shared exactly with the neighbours' prisms: no cracks).
// The triangle's data comes from t_faces (prisms.py's face_table), row-major by face: the
// geometry stage fetches it (prism_fetch), the fragment stage unpacks it (prism_load).

#define PRISM_FACES_PER_ROW 512
#define PRISM_TEXELS 6

uniform sampler2D t_faces;

vec3 g_p0, g_e1, g_e2, g_n0, g_dn1, g_dn2;
vec2 g_uv0;
vec4 g_duv;   // (uv1 - uv0, uv2 - uv0)

// The face's texels (the geometry stage reads them once per triangle)
void prism_fetch(int face, out vec4 t[PRISM_TEXELS]) {
    ivec2 at = ivec2((face % PRISM_FACES_PER_ROW) * PRISM_TEXELS, face / PRISM_FACES_PER_ROW);
    for (int i = 0; i < PRISM_TEXELS; ++i) t[i] = texelFetch(t_faces, at + ivec2(i, 0), 0);
}

// The triangle from its texels (the fragment stage gets them as flat inputs)
void prism_load(vec4 t[PRISM_TEXELS]) {
    g_p0 = t[0].xyz; g_e1 = t[1].xyz; g_e2 = t[2].xyz; g_n0 = t[3].xyz; g_dn1 = t[4].xyz;
    g_dn2 = t[5].xyz;
    g_uv0 = vec2(t[0].w, t[1].w);
    g_duv = vec4(t[2].w, t[3].w, t[4].w, t[5].w);
}

#endif
