#ifndef FUR_GLSL
#define FUR_GLSL
// Shells-and-fins fur, shared by the base, shell and fin programs: where a strand goes (combing,
// gravity, wind) and what depends on the height alone (colour, self-shadowing), which the shells'
// vertex shader evaluates once per shell. Positions are object space; h runs from 0 at the root
// to 1 at the tip of the longest strand. Fragment side (coverage, lighting): fur_shade.glsl.

// --- where the strand goes -----------------------------------------------------------------
uniform sampler3D t_comb;    // rgb: combing direction (object space), a: length map; on [-1,1]^3
uniform float u_length;      // object units
uniform float u_comb;
uniform float u_length_variation;
uniform float u_gravity;
uniform float u_wind;
uniform float u_wind_frequency;  // Hz
uniform float u_time;
uniform vec3 u_gravity_obj;  // unit "down" in object space
uniform vec3 u_wind_obj;     // unit wind direction in object space
uniform float u_strands;     // strands per object unit (the strand texture's cells)

vec3 fur_field_uvw(vec3 p) { return clamp(p * 0.5 + 0.5, 0.0, 1.0); }

vec4 fur_comb(vec3 root) { return textureLod(t_comb, fur_field_uvw(root), 0.0); }

// The bend at the tip, relative to the length: the comb along the surface, gravity and a gust
// of wind that sways with time and position. Pushed into the skin, a strand mostly flattens.
vec3 fur_bend(vec3 root, vec3 n, vec4 comb) {
    vec3 along = comb.xyz - n * dot(comb.xyz, n);
    float phase = 6.2831853 * u_wind_frequency * u_time;
    float gust = 0.55 + 0.3 * sin(phase + dot(root, vec3(3.1, 1.7, 2.3)))
               + 0.15 * sin(1.73 * phase + dot(root, vec3(-2.3, 4.1, 1.3)));
    vec3 b = u_comb * along + u_gravity * u_gravity_obj + u_wind * gust * u_wind_obj;
    return b - n * (0.85 * min(dot(b, n), 0.0));
}

// A strand as far as its height does not matter: unit surface normal, bend, length.
struct FurStrand {
    vec3 n;
    vec3 b;
    float len;
};

FurStrand fur_strand_at(vec3 root, vec3 n) {
    vec4 comb = fur_comb(root);
    return FurStrand(n, fur_bend(root, n, comb), u_length * mix(1.0, comb.a, u_length_variation));
}

// Offset from the root of the strand point at height h and the strand's direction there: the
// strand keeps its length while the bend grows towards the tip.
vec3 fur_strand_point(FurStrand s, float h, out vec3 dir) {
    dir = normalize(s.n + 2.0 * h * s.b);
    return s.len * h * normalize(s.n + h * s.b);
}

vec3 fur_strand(vec3 root, vec3 n, float h, out vec3 dir) {
    return fur_strand_point(fur_strand_at(root, n), h, dir);
}

// --- what depends on the height alone (per shell: computed by the vertex shader) ------------
uniform vec3 u_root_color;
uniform vec3 u_tip_color;
uniform float u_shadow;

vec3 fur_h_color(float h) { return mix(u_root_color, u_tip_color, h); }

// Self-shadowing approximation: light reaches the roots through the fur above them less.
float fur_occlusion(float h) { return 1.0 - u_shadow * pow(1.0 - h, 1.5); }

#endif
