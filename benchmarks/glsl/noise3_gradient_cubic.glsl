// noise3() = shaderplay gradient_noise_cubic, for benchmarks/bench_noise.py
#include "gradient_noise.glsl"
float noise3(vec3 p) { return gradient_noise_cubic(p); }
