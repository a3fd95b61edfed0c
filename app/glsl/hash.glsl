// hash.glsl - integer hashing for procedural noise (shaderplay shared library).
//
// pcg3d / pcg4d: Mark Jarzynski and Marc Olano, "Hash Functions for GPU Rendering",
// Journal of Computer Graphics Techniques 9(3), 2020. Pure uint32 arithmetic, so the result
// is bit-identical on every GPU (and in app/noise_ref.py). No fract(sin()) anywhere.
//
//   uvec3 pcg3d(uvec3 v)          uvec4 pcg4d(uvec4 v)
//   uint  pcg3d_1d(uint x)        uvec2 pcg3d_2d(uvec2 v)     (1D/2D variants built on pcg3d)
//   float hash_to_float(uint)     [0,1) from the top 24 bits; uvec2/3/4 overloads
//   float hash_to_snorm(uint)     [-1,1) from the top 24 bits; uvec2/3/4 overloads
//   uvec3 hash_lattice(int|ivec2|ivec3)   uvec4 hash_lattice(ivec4)   hash of a lattice cell
//   float hash11(uint) vec2 hash22(uvec2) vec3 hash33(uvec3) vec4 hash44(uvec4)  -> [0,1)
#ifndef SP_HASH_GLSL
#define SP_HASH_GLSL

uvec3 pcg3d(uvec3 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v ^= v >> 16u;
    v.x += v.y * v.z;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    return v;
}

uvec4 pcg4d(uvec4 v) {
    v = v * 1664525u + 1013904223u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    v ^= v >> 16u;
    v.x += v.y * v.w;
    v.y += v.z * v.x;
    v.z += v.x * v.y;
    v.w += v.y * v.z;
    return v;
}

uint pcg3d_1d(uint x) { return pcg3d(uvec3(x, 0u, 0u)).x; }
uvec2 pcg3d_2d(uvec2 v) { return pcg3d(uvec3(v, 0u)).xy; }

// top 24 bits -> float: exact, identical everywhere
float hash_to_float(uint x) { return float(x >> 8u) * (1.0 / 16777216.0); }
vec2 hash_to_float(uvec2 x) { return vec2(x >> 8u) * (1.0 / 16777216.0); }
vec3 hash_to_float(uvec3 x) { return vec3(x >> 8u) * (1.0 / 16777216.0); }
vec4 hash_to_float(uvec4 x) { return vec4(x >> 8u) * (1.0 / 16777216.0); }

float hash_to_snorm(uint x) { return float(x >> 8u) * (1.0 / 8388608.0) - 1.0; }
vec2 hash_to_snorm(uvec2 x) { return vec2(x >> 8u) * (1.0 / 8388608.0) - 1.0; }
vec3 hash_to_snorm(uvec3 x) { return vec3(x >> 8u) * (1.0 / 8388608.0) - 1.0; }
vec4 hash_to_snorm(uvec4 x) { return vec4(x >> 8u) * (1.0 / 8388608.0) - 1.0; }

// lattice cells (negative coordinates wrap as two's complement)
uvec3 hash_lattice(int c) { return pcg3d(uvec3(uint(c), 0u, 0u)); }
uvec3 hash_lattice(ivec2 c) { return pcg3d(uvec3(uvec2(c), 0u)); }
uvec3 hash_lattice(ivec3 c) { return pcg3d(uvec3(c)); }
uvec4 hash_lattice(ivec4 c) { return pcg4d(uvec4(c)); }

// convenience: random floats in [0,1) of integer inputs (e.g. uvec2(gl_FragCoord.xy), frame)
float hash11(uint x) { return hash_to_float(pcg3d_1d(x)); }
vec2 hash22(uvec2 v) { return hash_to_float(pcg3d_2d(v)); }
vec3 hash33(uvec3 v) { return hash_to_float(pcg3d(v)); }
vec4 hash44(uvec4 v) { return hash_to_float(pcg4d(v)); }

#endif // SP_HASH_GLSL
