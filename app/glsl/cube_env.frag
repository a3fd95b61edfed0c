#version 410 core
// Bakes a procedural (or equirectangular) environment into the face g_face of a cube map.
#include "cubemap.glsl"
#include "environment.glsl"
in vec2 g_uv;
flat in int g_face;
out vec4 f_color;
void main() {
    vec3 d = normalize(cube_direction(g_face, g_uv));
#if defined(ENV_EQUIRECT)
    vec3 c = env_equirect(d);
#elif ENV_KIND == 1
    vec3 c = env_studio(d);
#elif ENV_KIND == 2
    vec3 c = env_checker(d);
#else
    vec3 c = env_sky(d);
#endif
    f_color = vec4(c, 1.0);
}
