#version 410 core
// A round, soft-edged point (or a frame dot), darker with depth in the 3D view.
uniform vec3 u_point_color;   // linear
uniform vec3 u_frame_color;
uniform int u_is_frame;
uniform int u_view_mode;

in float v_depth;
out vec4 f_color;

void main() {
    if (u_is_frame == 1) {
        f_color = vec4(u_frame_color, 1.0);
        return;
    }
    vec2 d = gl_PointCoord * 2.0 - 1.0;
    float r = length(d);
    float a = clamp((1.0 - r) * 2.0, 0.0, 1.0);
    if (a <= 0.0) discard;
    float shade = u_view_mode == 1 ? mix(1.0, 0.45, v_depth) : 1.0;
    f_color = vec4(u_point_color * shade, a);
}
