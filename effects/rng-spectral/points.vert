#version 410 core
// One point per overlapping tuple: 2D (x_i, x_{i+1}) in the unit square filling the view, or
// 3D (x_i, x_{i+1}, x_{i+2}) in the unit cube through u_cloud_mvp (scene camera, orthographic,
// optionally the cube turned so RANDU's planes are edge-on in the default view).
// u_is_frame 1: the square's / cube's outline instead (frame_point, frame.glsl). One program
// draws both, so an edit of points.frag compiles one program and one fragment variant.
#include "sequences.glsl"
#include "frame.glsl"

uniform int u_generator;
uniform int u_seed;
uniform int u_view_mode;       // 0 2D, 1 3D
uniform float u_point_size;
uniform vec2 u_resolution;
uniform mat4 u_cloud_mvp;      // cube [-1, 1]^3 -> clip (set by effect.py)
uniform int u_is_frame;

out float v_depth;

vec3 tuple_at(uint n) {
    uint s = uint(u_seed);
    if (u_generator <= 1) {   // one jump, then single steps
        uint x0 = sequence_value(u_generator, n, s);
        uint x1 = u_generator == 0 ? (x0 * 65539u) & SP_MASK31
                                   : (x0 * 1103515245u + 12345u) & SP_MASK31;
        uint x2 = u_generator == 0 ? (x1 * 65539u) & SP_MASK31
                                   : (x1 * 1103515245u + 12345u) & SP_MASK31;
        return vec3(x0, x1, x2) * (1.0 / 2147483648.0);
    }
    // three elements of a hashed sequence (hashed_value, not sequence_value: the recurrences'
    // loops would be compiled three more times for nothing)
    return vec3(sequence_unit(u_generator, hashed_value(u_generator, n, s)),
                sequence_unit(u_generator, hashed_value(u_generator, n + 1u, s)),
                sequence_unit(u_generator, hashed_value(u_generator, n + 2u, s)));
}

void main() {
    if (u_is_frame == 1) {
        gl_Position = frame_point(gl_VertexID, u_view_mode, u_resolution, u_cloud_mvp);
        gl_PointSize = 1.0;
        v_depth = 0.5;
        return;
    }
    vec3 u = tuple_at(uint(gl_VertexID));
    gl_PointSize = u_point_size;
    if (u_view_mode == 0) {
        vec2 fit = vec2(min(1.0, u_resolution.y / u_resolution.x), min(1.0, u_resolution.x / u_resolution.y));
        gl_Position = vec4((u.xy * 2.0 - 1.0) * 0.92 * fit, 0.0, 1.0);
        v_depth = 0.5;
    } else {
        gl_Position = u_cloud_mvp * vec4(u * 2.0 - 1.0, 1.0);
        v_depth = clamp(0.5 + 0.5 * gl_Position.z, 0.0, 1.0);
    }
}
