#version 410 core
// The unit square (2D) or cube (3D) outline as a dotted line of points along its edges.
uniform int u_view_mode;
uniform vec2 u_resolution;
uniform mat4 u_cloud_mvp;

out float v_depth;

const int PER_EDGE = 400;

void main() {
    int edge = gl_VertexID / PER_EDGE;
    float t = float(gl_VertexID % PER_EDGE) / float(PER_EDGE - 1) * 2.0 - 1.0;
    gl_PointSize = 1.0;
    v_depth = 0.5;
    if (u_view_mode == 0) {
        vec2 fit = vec2(min(1.0, u_resolution.y / u_resolution.x), min(1.0, u_resolution.x / u_resolution.y));
        vec2 p = edge == 0 ? vec2(t, -1.0) : edge == 1 ? vec2(t, 1.0) : edge == 2 ? vec2(-1.0, t)
                                                                                : vec2(1.0, t);
        gl_Position = vec4(edge < 4 ? p * 0.92 * fit : vec2(9.0), 0.0, 1.0);
        return;
    }
    // 12 cube edges: 4 along each axis at the corners (+-1, +-1)
    int axis = edge / 4;
    vec2 c = vec2((edge & 1) == 0 ? -1.0 : 1.0, (edge & 2) == 0 ? -1.0 : 1.0);
    vec3 p = axis == 0 ? vec3(t, c) : axis == 1 ? vec3(c.x, t, c.y) : vec3(c, t);
    gl_Position = u_cloud_mvp * vec4(p, 1.0);
}
