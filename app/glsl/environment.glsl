// Procedural environments (linear light), looked up by a world-space direction. The host bakes
// one into a cube map (frame.cubemap("sky" | "studio" | "checker")); effects sample the cube.
#ifndef ENVIRONMENT_GLSL
#define ENVIRONMENT_GLSL

const vec3 ENV_SUN_DIR = vec3(0.4082, 0.4082, -0.8165);  // normalize(0.5, 0.5, -1)

vec3 env_sky(vec3 d) {
    d = normalize(d);
    float h = d.y;
    vec3 zenith = vec3(0.10, 0.25, 0.65), horizon = vec3(0.60, 0.72, 0.90);
    vec3 sky = mix(horizon, zenith, pow(clamp(h, 0.0, 1.0), 0.6));
    vec3 ground = mix(vec3(0.30, 0.26, 0.20), vec3(0.12, 0.10, 0.08), clamp(-h * 3.0, 0.0, 1.0));
    vec3 c = mix(ground, sky, smoothstep(-0.02, 0.02, h));
    float s = max(dot(d, ENV_SUN_DIR), 0.0);
    c += vec3(1.0, 0.85, 0.6) * (0.6 * pow(s, 64.0) + 8.0 * smoothstep(0.9990, 0.9994, s));
    return c;
}

// a soft-edged rectangle around direction `axis` (half extents in tangent units)
float env_softbox(vec3 d, vec3 axis, vec3 up, vec2 half_size, float soft) {
    axis = normalize(axis);
    float z = dot(d, axis);
    if (z <= 0.0) return 0.0;
    vec3 right = normalize(cross(axis, up));
    vec3 upv = cross(right, axis);
    vec2 p = vec2(dot(d, right), dot(d, upv)) / z;
    vec2 m = 1.0 - smoothstep(half_size - soft, half_size + soft, abs(p));
    return m.x * m.y;
}

vec3 env_studio(vec3 d) {
    d = normalize(d);
    vec3 c = mix(vec3(0.06, 0.06, 0.07), vec3(0.02, 0.02, 0.025), clamp(d.y * 0.5 + 0.5, 0.0, 1.0));
    c = mix(c, vec3(0.18, 0.17, 0.16), smoothstep(-0.15, -0.35, d.y));  // floor
    c += vec3(4.0, 3.9, 3.7) * env_softbox(d, vec3(0.0, 1.0, 0.0), vec3(0.0, 0.0, -1.0),
                                           vec2(0.6, 0.35), 0.08);
    c += vec3(2.6, 2.6, 2.8) * env_softbox(d, vec3(-0.8, 0.25, -0.55), vec3(0.0, 1.0, 0.0),
                                           vec2(0.25, 0.55), 0.05);
    c += vec3(3.0, 2.7, 2.3) * env_softbox(d, vec3(0.9, 0.15, -0.4), vec3(0.0, 1.0, 0.0),
                                           vec2(0.12, 0.7), 0.04);
    return c;
}

// A room of 8x8 checks per wall, each wall tinted so orientation and distortion are readable.
vec3 env_checker(vec3 d) {
    vec3 a = abs(d);
    vec2 uv; vec3 tint;
    if (a.x >= a.y && a.x >= a.z) {
        uv = d.zy / a.x; tint = d.x > 0.0 ? vec3(0.9, 0.3, 0.25) : vec3(0.3, 0.8, 0.35);
    } else if (a.y >= a.z) {
        uv = d.xz / a.y; tint = d.y > 0.0 ? vec3(0.85, 0.85, 0.85) : vec3(0.8, 0.65, 0.3);
    } else {
        uv = d.xy / a.z; tint = d.z > 0.0 ? vec3(0.3, 0.4, 0.9) : vec3(0.8, 0.3, 0.8);
    }
    vec2 cell = floor((uv * 0.5 + 0.5) * 8.0);
    float check = mod(cell.x + cell.y, 2.0);
    return tint * mix(0.15, 0.9, check);
}

#ifdef ENV_EQUIRECT
uniform sampler2D t_equirect;
// u = 0.5 looks along -Z and grows towards +X; v = 0 is the zenith (the image's top row)
vec3 env_equirect(vec3 d) {
    d = normalize(d);
    float u = 0.5 + atan(d.x, -d.z) / 6.28318530718;
    float v = acos(clamp(d.y, -1.0, 1.0)) / 3.14159265359;
    return textureLod(t_equirect, vec2(u, v), 0.0).rgb;
}
#endif
#endif
