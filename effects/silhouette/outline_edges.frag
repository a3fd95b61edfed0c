#version 410 core
// Image-space outline, pass 1 of 2: which pixel edges are depth discontinuities of the base
// pass. R: the edge between this pixel and the one to its right, G: the one above. An edge is a
// discontinuity when the linear depth on one side is not what either side's planar continuation
// predicts, by more than u_outline_depth times the nearer depth (scale-independent; a steep but
// continuous surface, like a sphere seen near its outline, predicts its own next pixel).
#include "depth.glsl"

uniform sampler2D t_depth;
uniform float u_outline_depth;  // relative depth jump

out vec4 frag_color;

float z_at(ivec2 p, ivec2 size) {
    return linear_depth(texelFetch(t_depth, clamp(p, ivec2(0), size - 1), 0).r);
}

// the edge between a and b = a + dir (a - dir and b + dir for the continuations)
float jump(ivec2 a, ivec2 dir, ivec2 size) {
    ivec2 b = a + dir;
    if (b.x >= size.x || b.y >= size.y) return 0.0;
    float za = z_at(a, size), zb = z_at(b, size);
    float za0 = z_at(a - dir, size), zb1 = z_at(b + dir, size);
    float limit = u_outline_depth * min(za, zb);
    bool from_a = abs(zb - (2.0 * za - za0)) > limit;
    bool from_b = abs(za - (2.0 * zb - zb1)) > limit;
    return abs(zb - za) > limit && from_a && from_b ? 1.0 : 0.0;
}

void main() {
    ivec2 size = textureSize(t_depth, 0);
    ivec2 p = ivec2(gl_FragCoord.xy);
    frag_color = vec4(jump(p, ivec2(1, 0), size), jump(p, ivec2(0, 1), size), 0.0, 1.0);
}
