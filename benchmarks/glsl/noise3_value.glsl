// noise3() = shaderplay value_noise, for benchmarks/bench_noise.py
#include "value_noise.glsl"
float noise3(vec3 p) { return value_noise(p); }
