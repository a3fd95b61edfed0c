#version 410 core
// What surrounds the object: the environment cube (static modes) or, for the dynamic
// environment, a checkered floor under the sky. Three ways in: the main view (a ray per pixel
// from the eye), one layered pass into all six cube faces (CUBE_LAYERED: face from the geometry
// shader) and one face a pass (CUBE_FACE: u_face).
#include "cubemap.glsl"
#include "environment.glsl"

uniform samplerCube t_env;
uniform int u_floor;          // 1: dynamic scene (floor + sky)
uniform float u_floor_y;
uniform vec3 u_origin;        // eye, or the cube map's centre
#if defined(CUBE_LAYERED)
in vec2 g_uv;
flat in int g_face;
#elif defined(CUBE_FACE)
in vec2 v_uv;
uniform int u_face;
#else
in vec2 v_uv;
uniform mat4 u_inv_view_proj;
#endif
out vec4 f_color;

vec3 backdrop(vec3 o, vec3 d) {
    vec3 sky = texture(t_env, d).rgb;
    if (u_floor == 0 || d.y >= -1e-4) return sky;
    float t = (u_floor_y - o.y) / d.y;
    vec3 p = o + d * t;
    vec2 cell = floor(p.xz / 0.5);
    float check = mod(cell.x + cell.y, 2.0);
    vec3 c = mix(vec3(0.10, 0.10, 0.11), vec3(0.55, 0.53, 0.50), check);
    c *= 0.35 + 0.65 * max(ENV_SUN_DIR.y, 0.0);
    return mix(c, sky, smoothstep(6.0, 14.0, length(p.xz)));
}

void main() {
#if defined(CUBE_LAYERED)
    vec3 d = normalize(cube_direction(g_face, g_uv));
#elif defined(CUBE_FACE)
    vec3 d = normalize(cube_direction(u_face, v_uv));
#else
    vec4 a = u_inv_view_proj * vec4(v_uv * 2.0 - 1.0, -1.0, 1.0);
    vec4 b = u_inv_view_proj * vec4(v_uv * 2.0 - 1.0, 1.0, 1.0);
    vec3 d = normalize(b.xyz / b.w - a.xyz / a.w);
#endif
    f_color = vec4(backdrop(u_origin, d), 1.0);
}
