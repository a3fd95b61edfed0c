#version 410 core
// Displacement mapping, geometry stage: the prism over each triangle -- its bottom (the
// triangle), its top (the corners moved along their vertex normals by the height scale) and
// three side walls -- carrying the prism coordinates c = (b1, b2, t) of each corner (the
// fragment stage gets them interpolated at the ray's entry) and the face's index into the
// face table (prism.glsl). Faces turned away from the eye are not emitted; the walls face
// outwards and the bottom faces into the mesh. 18 vertices x 8 components.
layout(triangles) in;
layout(triangle_strip, max_vertices = 18) out;

in vec3 v_object[];
in vec3 v_object_normal[];

uniform mat4 u_mvp;
uniform vec3 u_eye_obj;
uniform float u_height_scale;   // H, object units

out vec3 g_coord;               // (b1, b2, t) of this point of the prism
flat out int g_face;

const vec2 CORNER_B[3] = vec2[3](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.0, 1.0));

vec3 corner_p[6];               // 0..2 bottom, 3..5 top

void emit(int corner, float t) {
    g_coord = vec3(CORNER_B[corner], t);
    g_face = gl_PrimitiveIDIn;
    gl_Position = u_mvp * vec4(corner_p[corner + (t > 0.5 ? 3 : 0)], 1.0);
    EmitVertex();
}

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
    // top (the triangle's winding: faces out) and bottom (reversed: faces in)
    if (faces_eye(corner_p[3], corner_p[4], corner_p[5])) {
        emit(0, 1.0); emit(1, 1.0); emit(2, 1.0);
        EndPrimitive();
    }
    if (u_height_scale <= 0.0) return;    // a flat prism is its top
    if (!faces_eye(corner_p[0], corner_p[1], corner_p[2])) {
        emit(0, 0.0); emit(2, 0.0); emit(1, 0.0);
        EndPrimitive();
    }
    // side walls over the edges i -> j, outward; the diagonal runs from the lexicographically
    // smaller end's bottom to the other end's top, the same in both prisms sharing the wall
    for (int i = 0; i < 3; ++i) {
        int j = (i + 1) % 3;
        vec3 a = corner_p[i], b = corner_p[j], at = corner_p[i + 3], bt = corner_p[j + 3];
        if (less_than(a, b)) {
            if (!faces_eye(b, bt, a) && !faces_eye(a, bt, at)) continue;
            emit(j, 0.0); emit(j, 1.0); emit(i, 0.0); emit(i, 1.0);
        } else {
            if (!faces_eye(a, b, at) && !faces_eye(at, b, bt)) continue;
            emit(i, 0.0); emit(j, 0.0); emit(i, 1.0); emit(j, 1.0);
        }
        EndPrimitive();
    }
}
