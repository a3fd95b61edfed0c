#ifndef SP_PHONG_GLSL
#define SP_PHONG_GLSL
// Phong shading of an albedo under the scene's directional light (the procedural-texture
// effects share it). n, l, v normalised, one space; colours linear.
#include "lighting.glsl"

vec3 phong_shade(vec3 albedo, vec3 n, vec3 l, vec3 v, vec3 light_color, float ambient,
                 float specular, float shininess) {
    return albedo * light_color * lambert(n, l, ambient)
         + specular * phong_specular(n, l, v, shininess) * light_color;
}

#endif
