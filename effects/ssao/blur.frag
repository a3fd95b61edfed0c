#version 410 core
// Depth-aware box blur of the AO term over (2 u_blur + 1)^2 pixels: neighbours further than
// 5% of the receiver's depth away (another surface) are left out.
uniform sampler2D t_ao;
uniform sampler2D t_pos;
uniform int u_blur;
in vec2 v_uv;
out vec4 f_ao;
void main() {
    ivec2 px = ivec2(gl_FragCoord.xy);
    ivec2 size = textureSize(t_ao, 0);
    float z = texelFetch(t_pos, px, 0).z;
    float sum = 0.0, wsum = 0.0;
    for (int y = -4; y <= 4; ++y) {
        if (abs(y) > u_blur) continue;
        for (int x = -4; x <= 4; ++x) {
            if (abs(x) > u_blur) continue;
            ivec2 q = clamp(px + ivec2(x, y), ivec2(0), size - 1);
            vec4 g = texelFetch(t_pos, q, 0);
            float w = (g.w > 0.0 && abs(g.z - z) <= 0.05 * abs(z)) ? 1.0 : 0.0;
            sum += w * texelFetch(t_ao, q, 0).r;
            wsum += w;
        }
    }
    float a = wsum > 0.0 ? sum / wsum : texelFetch(t_ao, px, 0).r;
    f_ao = vec4(a, 0.0, 0.0, 1.0);
}
