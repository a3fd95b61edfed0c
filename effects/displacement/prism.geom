#version 410 core
// Displacement mapping, geometry stage: the prism over each triangle -- its bottom (the
// triangle), its top (the corners moved along their vertex normals by the height scale) and
// three side walls -- with what the fragment stage needs to ray-cast the height field in the
// prism's own coordinates: c = (b1, b2, t) at every prism corner (interpolated to the entry
// point) and the triangle's corners, normals and UVs (flat). Walls face outwards, so back
// faces can be culled; the bottom faces into the mesh. 18 vertices x 34 components.
#include "prism.glsl"

layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

in vec3 v_object[];
in vec3 v_object_normal[];
in vec2 v_uv[];

uniform mat4 u_mvp;
uniform float u_height_scale;   // H, object units
uniform int u_has_uvs;

out vec3 g_coord;               // (b1, b2, t) of this point of the prism
out vec3 g_object;              // object-space position of this point of the prism
flat out vec3 g_p0;
flat out vec3 g_e1;
flat out vec3 g_e2;
flat out vec3 g_n0;
flat out vec3 g_dn1;
flat out vec3 g_dn2;
flat out vec2 g_uv0;
flat out vec4 g_duv;            // (uv1 - uv0, uv2 - uv0)

const vec2 CORNER_B[3] = vec2[3](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.0, 1.0));

vec3 base_p[3];
vec3 top_p[3];
vec2 uv[3];

void emit(int corner, float t) {
    vec3 p = t > 0.5 ? top_p[corner] : base_p[corner];
    g_coord = vec3(CORNER_B[corner], t);
    g_object = p;
    g_p0 = base_p[0];
    g_e1 = base_p[1] - base_p[0];
    g_e2 = base_p[2] - base_p[0];
    g_n0 = v_object_normal[0];
    g_dn1 = v_object_normal[1] - v_object_normal[0];
    g_dn2 = v_object_normal[2] - v_object_normal[0];
    g_uv0 = uv[0];
    g_duv = vec4(uv[1] - uv[0], uv[2] - uv[0]);
    gl_Position = u_mvp * vec4(p, 1.0);
    EmitVertex();
}

void main() {
    vec3 face = cross(v_object[1] - v_object[0], v_object[2] - v_object[0]);
    if (dot(face, face) == 0.0) return;   // degenerate: no prism coordinates
    for (int i = 0; i < 3; ++i) {
        base_p[i] = v_object[i];
        top_p[i] = v_object[i] + u_height_scale * v_object_normal[i];
        uv[i] = u_has_uvs != 0 ? v_uv[i] : prism_fallback_uv(v_object[i], face);
    }
    // top (same winding as the triangle: faces out) and bottom (reversed: faces in)
    emit(0, 1.0); emit(1, 1.0); emit(2, 1.0);
    EndPrimitive();
    if (u_height_scale <= 0.0) return;    // a flat prism is its top
    emit(0, 0.0); emit(2, 0.0); emit(1, 0.0);
    EndPrimitive();
    // side walls over the edges i -> j, outward; the diagonal runs from the lexicographically
    // smaller end's bottom to the other end's top, the same in both prisms sharing the wall
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3;
        if (prism_less(base_p[i], base_p[j])) {
            emit(j, 0.0); emit(j, 1.0); emit(i, 0.0); emit(i, 1.0);
        } else {
            emit(i, 0.0); emit(j, 0.0); emit(i, 1.0); emit(j, 1.0);
        }
        EndPrimitive();
    }
}
