#version 410 core
// Pass 1 (front faces culled): the nearest back face's outward world normal and its view depth
// (the positive view-space distance along the camera axis; 0 where no back face was drawn).
centroid in vec3 v_world;
centroid in vec3 v_normal;
uniform mat4 u_view;
out vec4 f_back;
void main() {
    float z = -(u_view * vec4(v_world, 1.0)).z;
    f_back = vec4(normalize(v_normal), z);
}
