#version 410 core
// Evaluates warped-noise's contraction map contract() at the object x/y stored in u_points
// (tests/test_warped_contraction.py): r.xy = contract(vec3(q.xy, 0)).xy.
#include "warped.glsl"

uniform sampler2D u_points;
out vec4 frag;

void main() {
    vec4 q = texelFetch(u_points, ivec2(gl_FragCoord.xy), 0);
    frag = vec4(contract(vec3(q.xy, 0.0)).xy, 0.0, 1.0);
}
