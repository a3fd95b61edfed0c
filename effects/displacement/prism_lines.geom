#version 410 core
// Displacement mapping, the "wireframe" view: the nine edges of each triangle's prism
// (bottom, top, the three uprights) as lines, depth-tested against the displaced surface.
// 14 vertices x 4 components.
layout(triangles) in;
layout(line_strip, max_vertices = 14) out;

in vec3 v_object[];
in vec3 v_object_normal[];

uniform mat4 u_mvp;
uniform float u_height_scale;

void corner(int i, float t) {
    gl_Position = u_mvp * vec4(v_object[i] + t * u_height_scale * v_object_normal[i], 1.0);
    EmitVertex();
}

void main() {
    for (int k = 0; k < 2; ++k) {          // bottom and top loops
        float t = float(k);
        corner(0, t); corner(1, t); corner(2, t); corner(0, t);
        EndPrimitive();
    }
    for (int i = 0; i < 3; ++i) {          // uprights
        corner(i, 0.0); corner(i, 1.0);
        EndPrimitive();
    }
}
