#ifndef SP_GS_LINES_GLSL
#define SP_GS_LINES_GLSL
// Screen-space lines for geometry shaders: the core profile has no wide lines, so a segment
// becomes a quad (triangle strip of 4 vertices) of a given width in pixels, clipped to the near
// plane, extended by half its width at both ends so consecutive segments join without gaps.
//
// Outputs (noperspective, i.e. linear in screen space): g_line.x = signed distance from the
// centre line in pixels, g_line.y = half width in pixels (lines.frag turns them into an
// anti-aliased edge); g_center = window position (pixels) and depth of the nearest point of
// the centre line, for an occlusion test of the line itself rather than of each fragment of
// its quad (half of a silhouette quad lies over the surface it outlines). The including
// shader defines
//     void sp_line_outputs() { ... }
// which sets its own outputs; it is called before every EmitVertex (outputs are undefined
// after EmitVertex, so they must be written per vertex).

noperspective out vec2 g_line;
noperspective out vec3 g_center;

void sp_line_outputs();

// p moved towards the eye by d (object units): same screen position, nearer depth.
vec3 sp_toward_eye(vec3 p, vec3 eye, float d) {
    vec3 e = eye - p;
    float len = length(e);
    return len > 0.0 ? p + e * (min(d, 0.5 * len) / len) : p;
}

// Emit one quad for the clip-space segment a-b, width_px wide (+1 px for anti-aliasing);
// nothing for a width <= 0.
void sp_emit_line(vec4 a, vec4 b, float width_px, vec2 resolution) {
    if (!(width_px > 0.0)) return;
    // clip against the near plane z = -w (points behind the eye would flip sides)
    float da = a.z + a.w, db = b.z + b.w;
    if (da < 0.0 && db < 0.0) return;
    if (da < 0.0) a = mix(a, b, da / (da - db));
    else if (db < 0.0) b = mix(b, a, db / (db - da));
    a.w = max(a.w, 1e-6);
    b.w = max(b.w, 1e-6);
    vec2 sa = a.xy / a.w * 0.5 * resolution;  // pixels from the centre
    vec2 sb = b.xy / b.w * 0.5 * resolution;
    vec2 d = sb - sa;
    float len = length(d);
    d = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 side = vec2(-d.y, d.x);
    float h = 0.5 * width_px + 0.5;  // half width with the AA fringe
    float hw = 0.5 * width_px;
    vec2 px_to_ndc = 2.0 / resolution;
    for (int i = 0; i < 4; ++i) {
        bool at_b = i >= 2;
        float sgn = (i % 2 == 0) ? -1.0 : 1.0;
        vec4 c = at_b ? b : a;
        vec2 s = (at_b ? sb + d * hw : sa - d * hw) + side * (sgn * h);
        gl_Position = vec4(s * px_to_ndc * c.w, c.z, c.w);
        g_line = vec2(sgn * h, hw);
        g_center = vec3((at_b ? sb + d * hw : sa - d * hw) + 0.5 * resolution,
                        0.5 + 0.5 * c.z / c.w);
        sp_line_outputs();
        EmitVertex();
    }
    EndPrimitive();
}

#endif
