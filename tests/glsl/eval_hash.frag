#version 410 core
// Evaluates one hash-library function per fragment on the uint words stored in u_words.
// u_func codes are listed in tests/glsl_harness.py (HASH_FUNCS).
#include "hash.glsl"

uniform usampler2D u_words;
uniform int u_func;
out uvec4 frag;

void main() {
    uvec4 q = texelFetch(u_words, ivec2(gl_FragCoord.xy), 0);
    uvec4 r = uvec4(0u);
    switch (u_func) {
    case 1: r.xyz = pcg3d(q.xyz); break;
    case 2: r = pcg4d(q); break;
    case 3: r.x = pcg3d_1d(q.x); break;
    case 4: r.xy = pcg3d_2d(q.xy); break;
    case 5: r = floatBitsToUint(hash_to_float(q)); break;
    case 6: r = floatBitsToUint(hash_to_snorm(q)); break;
    case 7: r.xyz = hash_lattice(ivec3(q.xyz)); break;
    case 8: r = hash_lattice(ivec4(q)); break;
    default: r = uvec4(0xdeadbeefu);
    }
    frag = r;
}
