#version 410 core
// Transform-feedback capture of the raw sequences for the tests: element gl_VertexID of the
// selected generator and its two successors.
#include "sequences.glsl"

uniform int u_generator;
uniform int u_seed;

flat out uvec3 v_seq;

void main() {
    uint n = uint(gl_VertexID);
    uint s = uint(u_seed);
    v_seq = uvec3(sequence_value(u_generator, n, s), sequence_value(u_generator, n + 1u, s),
                  sequence_value(u_generator, n + 2u, s));
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
