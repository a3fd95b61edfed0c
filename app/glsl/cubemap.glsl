// Cube-map face conventions (GL's): faces +X -X +Y -Y +Z -Z are layers 0..5; texel (s, t) in
// [0,1]^2 of a face, with t = 0 the face's first row, looks along cube_direction(face, st).
#ifndef CUBEMAP_GLSL
#define CUBEMAP_GLSL
vec3 cube_direction(int face, vec2 st) {
    vec2 c = st * 2.0 - 1.0;  // (sc, tc)
    if (face == 0) return vec3(1.0, -c.y, -c.x);
    if (face == 1) return vec3(-1.0, -c.y, c.x);
    if (face == 2) return vec3(c.x, 1.0, c.y);
    if (face == 3) return vec3(c.x, -1.0, -c.y);
    if (face == 4) return vec3(c.x, -c.y, 1.0);
    return vec3(-c.x, -c.y, -1.0);
}
#endif
