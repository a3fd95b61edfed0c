#version 410 core
// Anti-aliased screen-space lines from gs_lines.glsl: coverage from the pixel distance to the
// centre line, blended over what is already in the target.
// SP_LINES_DEPTH_TEXTURE: the line is hidden where the *centre line* is behind t_depth (the
// farthest depth of the 3x3 pixels around it, so a silhouette is not buried by the surface
// it outlines); draw with the depth test off. Otherwise the hardware depth test decides.
noperspective in vec2 g_line;
noperspective in vec3 g_center;
in vec3 g_color;

#ifdef SP_LINES_DEPTH_TEXTURE
uniform sampler2D t_depth;
#endif

out vec4 frag_color;

void main() {
    float coverage = clamp(g_line.y + 0.5 - abs(g_line.x), 0.0, 1.0);
    if (coverage <= 0.004) discard;
#ifdef SP_LINES_DEPTH_TEXTURE
    ivec2 size = textureSize(t_depth, 0);
    ivec2 c = ivec2(floor(g_center.xy));
    float far_depth = 0.0;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
            far_depth = max(far_depth, texelFetch(t_depth, clamp(c + ivec2(x, y), ivec2(0),
                                                                  size - 1), 0).r);
    if (g_center.z > far_depth + 1e-6) discard;
#endif
    frag_color = vec4(g_color, coverage);
}
