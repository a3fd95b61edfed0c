// Screen-space helpers: from a depth-buffer value back to view space (SSAO, refraction, fog).
// Needs the standard uniforms u_inv_proj, u_near, u_far (set by the host when declared).
#ifndef SP_DEPTH_GLSL
#define SP_DEPTH_GLSL

uniform mat4 u_inv_proj;
uniform float u_near;
uniform float u_far;

// Positive view-space distance along -z of a depth-buffer value d in [0, 1] (perspective).
float linear_depth(float d) {
    float z = d * 2.0 - 1.0;
    return 2.0 * u_near * u_far / (u_far + u_near - z * (u_far - u_near));
}

// The view-space point at screen uv in [0, 1]² with depth-buffer value d.
vec3 view_position(vec2 uv, float d) {
    vec4 p = u_inv_proj * vec4(vec3(uv, d) * 2.0 - 1.0, 1.0);
    return p.xyz / p.w;
}

// The depth-buffer value of a view-space point (the inverse of view_position's depth).
float depth_of(vec3 view_pos, mat4 proj) {
    vec4 c = proj * vec4(view_pos, 1.0);
    return c.z / c.w * 0.5 + 0.5;
}

#endif
