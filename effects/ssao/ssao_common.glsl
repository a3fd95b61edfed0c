#ifndef SSAO_COMMON_GLSL
#define SSAO_COMMON_GLSL
// G-buffer access shared by both SSAO methods.
uniform sampler2D t_pos;      // view-space position, w = 1 on the mesh
uniform sampler2D t_normal;   // view-space normal
uniform sampler2D t_noise;    // 4 x 4 random rotations (tiled over the screen)
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform float u_radius;       // R, mesh units
uniform int u_samples;
uniform float u_bias;
uniform float u_power;

// screen uv (0..1) of a view-space point
vec2 project_uv(vec3 p) {
    vec4 c = u_proj * vec4(p, 1.0);
    return c.xy / c.w * 0.5 + 0.5;
}

float finish(float a) { return pow(clamp(a, 0.0, 1.0), u_power); }
#endif
