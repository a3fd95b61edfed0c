#version 410 core
// Replays the full-screen triangle into the six faces of a layered cube-map target (gl_Layer).
layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;
in vec2 v_uv[];
out vec2 g_uv;
flat out int g_face;
void main() {
    for (int i = 0; i < 3; ++i) {
        gl_Layer = gl_InvocationID;
        g_face = gl_InvocationID;
        g_uv = v_uv[i];
        gl_Position = gl_in[i].gl_Position;
        EmitVertex();
    }
    EndPrimitive();
}
