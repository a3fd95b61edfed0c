#version 330 core
// Dear ImGui fragment shader: vertex colour modulated by the bound texture
// (font atlas, Alpha8 atlas swizzled to 111R, or a user texture).

uniform sampler2D u_texture;

in vec2 v_uv;
in vec4 v_color;

out vec4 f_color;

void main() {
    f_color = v_color * texture(u_texture, v_uv);
}
