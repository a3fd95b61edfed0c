#ifndef RNG_FRAME_GLSL
#define RNG_FRAME_GLSL
// The unit square (2D, view_mode 0) or cube (3D) outline as a dotted line of points along its
// edges: point i of FRAME_PER_EDGE per edge, 4 or 12 edges (effect.py draws edges * 400).

const int FRAME_PER_EDGE = 400;

vec4 frame_point(int i, int view_mode, vec2 resolution, mat4 cloud_mvp) {
    int edge = i / FRAME_PER_EDGE;
    float t = float(i % FRAME_PER_EDGE) / float(FRAME_PER_EDGE - 1) * 2.0 - 1.0;
    if (view_mode == 0) {
        vec2 fit = vec2(min(1.0, resolution.y / resolution.x), min(1.0, resolution.x / resolution.y));
        vec2 p = edge == 0 ? vec2(t, -1.0) : edge == 1 ? vec2(t, 1.0) : edge == 2 ? vec2(-1.0, t)
                                                                                : vec2(1.0, t);
        return vec4(edge < 4 ? p * 0.92 * fit : vec2(9.0), 0.0, 1.0);
    }
    // 12 cube edges: 4 along each axis at the corners (+-1, +-1)
    int axis = edge / 4;
    vec2 c = vec2((edge & 1) == 0 ? -1.0 : 1.0, (edge & 2) == 0 ? -1.0 : 1.0);
    vec3 p = axis == 0 ? vec3(t, c) : axis == 1 ? vec3(c.x, t, c.y) : vec3(c, t);
    return cloud_mvp * vec4(p, 1.0);
}

#endif
