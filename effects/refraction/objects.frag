#version 410 core
#include "environment.glsl"
in vec3 v_world;
in vec3 v_normal;
flat in int v_id;
out vec4 f_color;
const vec3 PALETTE[4] = vec3[4](vec3(0.80, 0.12, 0.08), vec3(0.90, 0.65, 0.08),
                                vec3(0.08, 0.25, 0.85), vec3(0.10, 0.65, 0.20));
void main() {
    vec3 n = normalize(v_normal);
    float diffuse = max(dot(n, ENV_SUN_DIR), 0.0);
    f_color = vec4(PALETTE[v_id & 3] * (0.25 + 0.9 * diffuse), 1.0);
}
