#version 410 core
// One point per vertex, placed on the vertex's own texel (gl_VertexID) of the accumulator:
// the visibility of direction u_dir from the vertex, from the peeled layers in front of it.
in vec3 in_position;
in vec3 in_normal;

uniform mat4 u_dir_mvp;
uniform vec3 u_dir;          // towards the peel camera (the ray direction), object space
uniform float u_range;       // distance the [0, 1] depth range spans
uniform float u_texel;       // size of one peel texel in mesh units
uniform float u_feeler;      // occlusion feeler length (mesh units)
uniform float u_bias;        // constant depth bias in texels
uniform int u_layers;        // layers peeled (1..6)
uniform ivec2 u_acc_size;
#ifdef SP_KBUFFER
// all layers from one pass: a K-buffer of depth bits (0xffffffff: empty)
uniform usampler2DArray t_kbuf;

float layer(int k, ivec2 t) {
    uint v = texelFetch(t_kbuf, ivec3(t, k), 0).r;
    return v == 0xffffffffu ? 1.0 : uintBitsToFloat(v);
}

ivec2 layer_size() { return textureSize(t_kbuf, 0).xy; }
#else
uniform sampler2D t_peel0;
uniform sampler2D t_peel1;
uniform sampler2D t_peel2;
uniform sampler2D t_peel3;
uniform sampler2D t_peel4;
uniform sampler2D t_peel5;

float layer(int k, ivec2 t) {
    if (k == 0) return texelFetch(t_peel0, t, 0).r;
    if (k == 1) return texelFetch(t_peel1, t, 0).r;
    if (k == 2) return texelFetch(t_peel2, t, 0).r;
    if (k == 3) return texelFetch(t_peel3, t, 0).r;
    if (k == 4) return texelFetch(t_peel4, t, 0).r;
    return texelFetch(t_peel5, t, 0).r;
}

ivec2 layer_size() { return textureSize(t_peel0, 0); }
#endif

flat out vec2 v_add;        // (weight * visible, weight)

void main() {
    ivec2 cell = ivec2(gl_VertexID % u_acc_size.x, gl_VertexID / u_acc_size.x);
    gl_Position = vec4((vec2(cell) + 0.5) / vec2(u_acc_size) * 2.0 - 1.0, 0.0, 1.0);
    gl_PointSize = 1.0;
    vec3 n = normalize(in_normal);
    // one set of layers serves both u_dir and -u_dir: a vertex facing the peel camera looks
    // for the deepest layer in front of it, one facing away for the shallowest layer behind
    float w = dot(n, u_dir);
    bool towards = w > 0.0;
    w = abs(w);
    v_add = vec2(0.0);
    if (w <= 0.0) return;
    vec4 c = u_dir_mvp * vec4(in_position, 1.0);
    vec3 ndc = c.xyz / c.w;
    vec2 size = vec2(layer_size());
    ivec2 t = ivec2(floor((ndc.xy * 0.5 + 0.5) * size));
    float dp = ndc.z * 0.5 + 0.5;
    // The vertex's own surface at the texel's centre (not at the vertex): the depth of its
    // tangent plane there, so a layer counts only when it leaves that plane by the bias.
    mat3 a = mat3(u_dir_mvp);
    vec3 e1 = normalize(cross(n, abs(n.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0)));
    vec3 e2 = cross(n, e1);
    vec3 p1 = a * e1, p2 = a * e2;             // ndc per unit step along e1, e2
    vec2 off = (vec2(t) + 0.5) / size * 2.0 - 1.0 - ndc.xy;
    float det = p1.x * p2.y - p2.x * p1.y;
    float cap = 4.0 * u_texel / u_range;       // grazing: the plane is nearly edge-on
    float shift = 0.0;
    if (abs(det) > 1e-12) {
        float al = (off.x * p2.y - p2.x * off.y) / det;
        float be = (p1.x * off.y - off.x * p1.y) / det;
        shift = clamp(0.5 * (al * p1.z + be * p2.z), -cap, cap);
    }
    float dplane = dp + shift;
    float bias = u_texel * u_bias / u_range + (abs(shift) >= cap ? cap : 0.0);
    float reach = u_feeler / u_range;
    bool found = false;    // an occluder on the ray's side was peeled
    float gap = 0.0;       // its depth distance from the vertex
    bool unknown = true;   // every peeled layer lies on the vertex's near side
    for (int k = 0; k < 6; ++k) {
        if (k >= u_layers) break;
        float d = layer(k, t);
        if (d >= 1.0) { unknown = false; break; }     // no more surfaces
        if (towards) {
            if (d >= dplane - bias) { unknown = false; break; }
            gap = dp - d;                              // deepest in front so far
            found = true;
        } else if (d > dplane + bias) {
            gap = d - dp;                              // shallowest behind
            found = true;
            unknown = false;
            break;
        }
    }
    // facing the camera behind more surfaces than layers: the occluder in front was not
    // peeled but one is there (counted occluded); facing away on the last layer peeled:
    // what lies behind is unknown (counted open; more layers make this rarer)
    bool occluded = (found && gap <= reach) || (unknown && towards);
    v_add = vec2(occluded ? 0.0 : w, w);
}
