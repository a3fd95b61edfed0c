// simplex_noise.glsl - simplex noise 2D-4D (shaderplay shared library).
//
//   float simplex_noise(vec2|vec3|vec4 p)       in [-1, 1], mean 0
//   vec3  simplex_noise_grad(vec2 p)             (value, d/dx, d/dy)        analytic
//   vec4  simplex_noise_grad(vec3 p)             (value, d/dx, d/dy, d/dz)  analytic
//
// Ken Perlin's simplex noise in Stefan Gustavson's formulation (skew to a hypercubic lattice,
// find the simplex, sum radial kernels (r2 - |x|^2)^4 * dot(g, x) of its D+1 corners), with
// unit gradients from the pcg hash (2D: uniform angle; 3D/4D: normalised hashed cube point).
// r2 = 0.5 in every dimension keeps each kernel inside the simplices around its vertex, so the
// noise is continuous with continuous first derivatives (Gustavson's 0.6 in 3D/4D is not).
// Zeros: exactly 0 at the simplex vertices (points of the skewed integer lattice, including the
// origin); NOT zero at the integer points of the unskewed grid in general.
// Scale = 1 / max over a simplex of sum_c (r2-|x_c|^2)^4 |x_c| (the worst gradient choice), so
// |n| <= 1 is a bound, not an estimate (std ~0.54/0.27/0.14 for 2D/3D/4D).
#ifndef SP_SIMPLEX_NOISE_GLSL
#define SP_SIMPLEX_NOISE_GLSL

#include "hash.glsl"

#define SP_SIMPLEX_F2 0.366025403784
#define SP_SIMPLEX_G2 0.211324865405
#define SP_SIMPLEX_F3 (1.0 / 3.0)
#define SP_SIMPLEX_G3 (1.0 / 6.0)
#define SP_SIMPLEX_F4 0.309016994375
#define SP_SIMPLEX_G4 0.138196601125
#define SP_SIMPLEX_SCALE2 99.2
#define SP_SIMPLEX_SCALE3 107.6
#define SP_SIMPLEX_SCALE4 108.5

vec2 sp_simplex_grad2(uint h) {
    float a = hash_to_float(h) * 6.28318530718;
    return vec2(cos(a), sin(a));
}
vec3 sp_simplex_grad3(uvec3 h) {
    vec3 v = hash_to_snorm(h);
    return v * (1.0 / sqrt(max(dot(v, v), 1e-30)));
}
vec4 sp_simplex_grad4(uvec4 h) {
    vec4 v = hash_to_snorm(h);
    return v * (1.0 / sqrt(max(dot(v, v), 1e-30)));
}

float simplex_noise(vec2 p) {
    vec2 s = floor(p + (p.x + p.y) * SP_SIMPLEX_F2);
    vec2 x0 = p - s + (s.x + s.y) * SP_SIMPLEX_G2;
    vec2 i1 = x0.x > x0.y ? vec2(1.0, 0.0) : vec2(0.0, 1.0);
    vec2 x1 = x0 - i1 + SP_SIMPLEX_G2;
    vec2 x2 = x0 - 1.0 + 2.0 * SP_SIMPLEX_G2;
    ivec2 c = ivec2(s);
    vec2 g0 = sp_simplex_grad2(hash_lattice(c).x);
    vec2 g1 = sp_simplex_grad2(hash_lattice(c + ivec2(i1)).x);
    vec2 g2 = sp_simplex_grad2(hash_lattice(c + ivec2(1, 1)).x);
    vec3 m = max(0.5 - vec3(dot(x0, x0), dot(x1, x1), dot(x2, x2)), 0.0);
    vec3 m2 = m * m;
    vec3 m4 = m2 * m2;
    return SP_SIMPLEX_SCALE2 * dot(m4, vec3(dot(g0, x0), dot(g1, x1), dot(g2, x2)));
}

vec3 simplex_noise_grad(vec2 p) {
    vec2 s = floor(p + (p.x + p.y) * SP_SIMPLEX_F2);
    vec2 x0 = p - s + (s.x + s.y) * SP_SIMPLEX_G2;
    vec2 i1 = x0.x > x0.y ? vec2(1.0, 0.0) : vec2(0.0, 1.0);
    vec2 x1 = x0 - i1 + SP_SIMPLEX_G2;
    vec2 x2 = x0 - 1.0 + 2.0 * SP_SIMPLEX_G2;
    ivec2 c = ivec2(s);
    vec2 g0 = sp_simplex_grad2(hash_lattice(c).x);
    vec2 g1 = sp_simplex_grad2(hash_lattice(c + ivec2(i1)).x);
    vec2 g2 = sp_simplex_grad2(hash_lattice(c + ivec2(1, 1)).x);
    vec3 m = max(0.5 - vec3(dot(x0, x0), dot(x1, x1), dot(x2, x2)), 0.0);
    vec3 m2 = m * m;
    vec3 m4 = m2 * m2;
    vec3 gx = vec3(dot(g0, x0), dot(g1, x1), dot(g2, x2));
    vec3 t = 8.0 * m2 * m * gx;   // d/dx of m^4 = -8 m^3 x
    vec2 d = m4.x * g0 - t.x * x0;
    d += m4.y * g1 - t.y * x1;
    d += m4.z * g2 - t.z * x2;
    return SP_SIMPLEX_SCALE2 * vec3(dot(m4, gx), d);
}

float simplex_noise(vec3 p) {
    vec3 s = floor(p + (p.x + p.y + p.z) * SP_SIMPLEX_F3);
    vec3 x0 = p - s + (s.x + s.y + s.z) * SP_SIMPLEX_G3;
    // g = (x>=y, y>=z, z>x): the strict last test breaks the x=y=z tie, where three
    // cyclic >= tests would all pass and give a degenerate corner (i1 = 0)
    vec3 g = vec3(step(x0.yz, x0.xy), x0.z > x0.x ? 1.0 : 0.0);
    vec3 l = 1.0 - g;
    vec3 i1 = min(g, l.zxy);
    vec3 i2 = max(g, l.zxy);
    vec3 x1 = x0 - i1 + SP_SIMPLEX_G3;
    vec3 x2 = x0 - i2 + 2.0 * SP_SIMPLEX_G3;
    vec3 x3 = x0 - 1.0 + 3.0 * SP_SIMPLEX_G3;
    ivec3 c = ivec3(s);
    vec3 g0 = sp_simplex_grad3(hash_lattice(c));
    vec3 g1 = sp_simplex_grad3(hash_lattice(c + ivec3(i1)));
    vec3 g2 = sp_simplex_grad3(hash_lattice(c + ivec3(i2)));
    vec3 g3 = sp_simplex_grad3(hash_lattice(c + ivec3(1, 1, 1)));
    vec4 m = max(0.5 - vec4(dot(x0, x0), dot(x1, x1), dot(x2, x2), dot(x3, x3)), 0.0);
    vec4 m2 = m * m;
    vec4 m4 = m2 * m2;
    return SP_SIMPLEX_SCALE3 * dot(m4, vec4(dot(g0, x0), dot(g1, x1), dot(g2, x2), dot(g3, x3)));
}

vec4 simplex_noise_grad(vec3 p) {
    vec3 s = floor(p + (p.x + p.y + p.z) * SP_SIMPLEX_F3);
    vec3 x0 = p - s + (s.x + s.y + s.z) * SP_SIMPLEX_G3;
    // g = (x>=y, y>=z, z>x): the strict last test breaks the x=y=z tie, where three
    // cyclic >= tests would all pass and give a degenerate corner (i1 = 0)
    vec3 g = vec3(step(x0.yz, x0.xy), x0.z > x0.x ? 1.0 : 0.0);
    vec3 l = 1.0 - g;
    vec3 i1 = min(g, l.zxy);
    vec3 i2 = max(g, l.zxy);
    vec3 x1 = x0 - i1 + SP_SIMPLEX_G3;
    vec3 x2 = x0 - i2 + 2.0 * SP_SIMPLEX_G3;
    vec3 x3 = x0 - 1.0 + 3.0 * SP_SIMPLEX_G3;
    ivec3 c = ivec3(s);
    vec3 g0 = sp_simplex_grad3(hash_lattice(c));
    vec3 g1 = sp_simplex_grad3(hash_lattice(c + ivec3(i1)));
    vec3 g2 = sp_simplex_grad3(hash_lattice(c + ivec3(i2)));
    vec3 g3 = sp_simplex_grad3(hash_lattice(c + ivec3(1, 1, 1)));
    vec4 m = max(0.5 - vec4(dot(x0, x0), dot(x1, x1), dot(x2, x2), dot(x3, x3)), 0.0);
    vec4 m2 = m * m;
    vec4 m4 = m2 * m2;
    vec4 gx = vec4(dot(g0, x0), dot(g1, x1), dot(g2, x2), dot(g3, x3));
    vec4 t = 8.0 * m2 * m * gx;
    vec3 d = m4.x * g0 - t.x * x0;
    d += m4.y * g1 - t.y * x1;
    d += m4.z * g2 - t.z * x2;
    d += m4.w * g3 - t.w * x3;
    return SP_SIMPLEX_SCALE3 * vec4(dot(m4, gx), d);
}

float simplex_noise(vec4 p) {
    vec4 s = floor(p + (p.x + p.y + p.z + p.w) * SP_SIMPLEX_F4);
    vec4 x0 = p - s + (s.x + s.y + s.z + s.w) * SP_SIMPLEX_G4;
    // rank of each component among the four (ties to the lower index) orders the corners
    vec3 isX = step(x0.yzw, x0.xxx);   // x>=y, x>=z, x>=w
    vec3 isYZ = step(x0.zww, x0.yyz);  // y>=z, y>=w, z>=w
    vec4 rank = vec4(isX.x + isX.y + isX.z,
                     (1.0 - isX.x) + isYZ.x + isYZ.y,
                     (1.0 - isX.y) + (1.0 - isYZ.x) + isYZ.z,
                     (1.0 - isX.z) + (1.0 - isYZ.y) + (1.0 - isYZ.z));
    vec4 i1 = clamp(rank - 2.0, 0.0, 1.0);
    vec4 i2 = clamp(rank - 1.0, 0.0, 1.0);
    vec4 i3 = clamp(rank, 0.0, 1.0);
    vec4 x1 = x0 - i1 + SP_SIMPLEX_G4;
    vec4 x2 = x0 - i2 + 2.0 * SP_SIMPLEX_G4;
    vec4 x3 = x0 - i3 + 3.0 * SP_SIMPLEX_G4;
    vec4 x4 = x0 - 1.0 + 4.0 * SP_SIMPLEX_G4;
    ivec4 c = ivec4(s);
    vec4 g0 = sp_simplex_grad4(hash_lattice(c));
    vec4 g1 = sp_simplex_grad4(hash_lattice(c + ivec4(i1)));
    vec4 g2 = sp_simplex_grad4(hash_lattice(c + ivec4(i2)));
    vec4 g3 = sp_simplex_grad4(hash_lattice(c + ivec4(i3)));
    vec4 g4 = sp_simplex_grad4(hash_lattice(c + ivec4(1, 1, 1, 1)));
    vec4 m = max(0.5 - vec4(dot(x0, x0), dot(x1, x1), dot(x2, x2), dot(x3, x3)), 0.0);
    float m_4 = max(0.5 - dot(x4, x4), 0.0);
    vec4 m2 = m * m;
    vec4 m4 = m2 * m2;
    float m4_4 = (m_4 * m_4) * (m_4 * m_4);
    float n = dot(m4, vec4(dot(g0, x0), dot(g1, x1), dot(g2, x2), dot(g3, x3)));
    n += m4_4 * dot(g4, x4);
    return SP_SIMPLEX_SCALE4 * n;
}

#endif // SP_SIMPLEX_NOISE_GLSL
