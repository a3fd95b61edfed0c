#ifndef SP_LIGHTING_GLSL
#define SP_LIGHTING_GLSL
// Directional-light helpers shared by effects. All vectors normalised, in one common space.

// Lambert diffuse term with the scene's ambient floor.
float lambert(vec3 n, vec3 l, float ambient) {
    return ambient + (1.0 - ambient) * max(dot(n, l), 0.0);
}

// Phong specular term r_s * cos^p(alpha) (reflection form), zero on the unlit side.
float phong_specular(vec3 n, vec3 l, vec3 v, float shininess) {
    if (dot(n, l) <= 0.0) return 0.0;
    vec3 r = reflect(-l, n);
    return pow(max(dot(r, v), 0.0), shininess);
}

#endif
