#version 410 core
// One pass into all six faces: invocation i draws the triangle into layer i (gl_Layer).
layout(triangles, invocations = 6) in;
layout(triangle_strip, max_vertices = 3) out;
uniform mat4 u_cube_view_proj[6];
in vec3 vs_world[];
in vec3 vs_normal[];
flat in int vs_id[];
out vec3 v_world;
out vec3 v_normal;
flat out int v_id;
void main() {
    for (int k = 0; k < 3; ++k) {
        gl_Layer = gl_InvocationID;
        v_world = vs_world[k];
        v_normal = vs_normal[k];
        v_id = vs_id[k];
        gl_Position = u_cube_view_proj[gl_InvocationID] * vec4(vs_world[k], 1.0);
        EmitVertex();
    }
    EndPrimitive();
}
