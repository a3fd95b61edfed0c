#version 410 core
// Image-space outline, pass 2 of 2: a line of u_thickness pixels centred on the discontinuous
// pixel edges of pass 1 (outline_edges.frag), in u_line_color, blended over the output. Coverage
// from the distance of this pixel's centre to the nearest such edge segment (anti-aliased like
// the geometry shader's quads: full within thickness/2, a one-pixel ramp outside).
uniform sampler2D t_edges;
uniform vec3 u_line_color;
uniform float u_thickness;  // pixels

out vec4 frag_color;

void main() {
    if (u_thickness <= 0.0) discard;
    ivec2 size = textureSize(t_edges, 0);
    ivec2 p = ivec2(gl_FragCoord.xy);
    float half_width = 0.5 * u_thickness;
    int r = int(ceil(half_width + 0.5));
    float best = 1e9;
    for (int y = -r; y <= r; ++y) {
        for (int x = -r; x <= r; ++x) {
            ivec2 s = p + ivec2(x, y);
            if (any(lessThan(s, ivec2(0))) || any(greaterThanEqual(s, size))) continue;
            vec2 e = texelFetch(t_edges, s, 0).rg;
            if (e.r > 0.5) {  // the vertical segment x = s.x + 0.5, y in [s.y - 0.5, s.y + 0.5]
                vec2 d = vec2(float(x) + 0.5, max(abs(float(y)) - 0.5, 0.0));
                best = min(best, length(d));
            }
            if (e.g > 0.5) {  // the horizontal segment y = s.y + 0.5
                vec2 d = vec2(max(abs(float(x)) - 0.5, 0.0), float(y) + 0.5);
                best = min(best, length(d));
            }
        }
    }
    float coverage = clamp(half_width + 0.5 - best, 0.0, 1.0);
    if (coverage <= 0.004) discard;
    frag_color = vec4(u_line_color, coverage);
}
