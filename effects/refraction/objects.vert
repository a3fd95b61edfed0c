#version 410 core
// The dynamic environment's objects: small instanced copies of the mesh orbiting on the floor.
in vec3 in_position;
in vec3 in_normal;
uniform float u_time;
uniform float u_orbit;       // radians per second
uniform float u_floor_y;
#if defined(CUBE_LAYERED)
out vec3 vs_world;
out vec3 vs_normal;
flat out int vs_id;
#else
uniform mat4 u_view_proj;    // the main view or one cube face
out vec3 v_world;
out vec3 v_normal;
flat out int v_id;
#endif

void main() {
    float a = u_time * u_orbit + float(gl_InstanceID) * 1.5707963 + 0.6;
    mat3 spin = mat3(cos(a), 0.0, -sin(a), 0.0, 1.0, 0.0, sin(a), 0.0, cos(a));
    vec3 centre = vec3(2.4 * cos(a), u_floor_y + 0.42, 2.4 * sin(a));
    vec3 w = centre + spin * (0.42 * in_position);
    vec3 n = spin * in_normal;
#if defined(CUBE_LAYERED)
    vs_world = w; vs_normal = n; vs_id = gl_InstanceID;
    gl_Position = vec4(w, 1.0);
#else
    v_world = w; v_normal = n; v_id = gl_InstanceID;
    gl_Position = u_view_proj * vec4(w, 1.0);
#endif
}
