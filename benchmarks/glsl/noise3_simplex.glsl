// noise3() = shaderplay simplex_noise, for benchmarks/bench_noise.py
#include "simplex_noise.glsl"
float noise3(vec3 p) { return simplex_noise(p); }
