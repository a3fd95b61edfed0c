#version 410 core
// G-buffer: attachment 0 = view-space position (w = 1 on the mesh, 0 background),
// attachment 1 = view-space normal (turned towards the eye for back faces).
in vec3 v_pos;
in vec3 v_normal;
layout(location = 0) out vec4 g_pos;
layout(location = 1) out vec4 g_normal;
void main() {
    vec3 n = normalize(v_normal);
    if (dot(n, -v_pos) < 0.0 && !gl_FrontFacing) n = -n;
    g_pos = vec4(v_pos, 1.0);
    g_normal = vec4(n, 1.0);
}
