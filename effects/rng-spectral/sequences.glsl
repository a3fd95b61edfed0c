#ifndef SP_RNG_SEQUENCES_GLSL
#define SP_RNG_SEQUENCES_GLSL
// The spectral test's generators, element n computed directly from gl_VertexID with integer
// arithmetic (effects/rng-spectral/sequences.py is the numpy reference, bit for bit):
//   0 RANDU       x_{n+1} = 65539 x_n mod 2^31, x_0 = 2 seed + 1:  x_n = 65539^n x_0 by
//                 square-and-multiply. uint arithmetic wraps mod 2^32 and 2^31 divides 2^32, so
//                 masking with 2^31 - 1 after each product is the exact residue mod 2^31.
//   1 rand() LCG  x_{n+1} = (1103515245 x_n + 12345) mod 2^31, x_0 = seed: the affine map is
//                 raised to the n-th power by square-and-multiply of (A, C) pairs.
//   2 sin-fract   u_n = fract(sin(12.9898 n + 78.233 seed) * 43758.5453) (float, device-dependent)
//   3 PCG         x_n = pcg3d(n, seed, 0).x (hash.glsl)
// sequence_value(g, n) returns the raw integer state (31 bits for RANDU/LCG, 32 for PCG, the
// float's bits for sin-fract); sequence_unit(g, n) maps it to [0, 1).
#include "hash.glsl"

const uint SP_MASK31 = 0x7FFFFFFFu;

// The square-and-multiply loops run while bits of n are left (at most 32 passes, as n halves
// each pass), not for a constant count: llvmpipe's compiler unrolls a loop of constant trip
// count, 32 copies of its body for every call, and that was most of this effect's JIT time.
uint randu_nth(uint n, uint x0) {
    uint x = x0 & SP_MASK31;
    uint a = 65539u;
    while (n != 0u) {
        if ((n & 1u) != 0u) x = (x * a) & SP_MASK31;
        a = (a * a) & SP_MASK31;
        n >>= 1u;
    }
    return x;
}

uint lcg_nth(uint n, uint x0) {
    uint a = 1103515245u, c = 12345u;   // the map f^(2^k): x -> a x + c
    uint ra = 1u, rc = 0u;              // the accumulated map
    while (n != 0u) {
        if ((n & 1u) != 0u) {
            ra = a * ra;
            rc = a * rc + c;
        }
        c = a * c + c;
        a = a * a;
        n >>= 1u;
    }
    return (ra * x0 + rc) & SP_MASK31;
}

float sin_fract(uint n, uint seed) {
    return fract(sin(12.9898 * float(n) + 78.233 * float(seed)) * 43758.5453);
}

// the generators without a recurrence (sin-fract, PCG): element n alone, cheap to inline
uint hashed_value(int generator, uint n, uint seed) {
    if (generator == 2) return floatBitsToUint(sin_fract(n, seed));
    return pcg3d(uvec3(n, seed, 0u)).x;
}

uint sequence_value(int generator, uint n, uint seed) {
    if (generator == 0) return randu_nth(n, 2u * seed + 1u);
    if (generator == 1) return lcg_nth(n, seed);
    return hashed_value(generator, n, seed);
}

float sequence_unit(int generator, uint value) {
    if (generator <= 1) return float(value) * (1.0 / 2147483648.0);
    if (generator == 2) return uintBitsToFloat(value);
    return hash_to_float(value);
}

#endif
