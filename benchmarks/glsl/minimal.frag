#version 330
out vec4 f;
void main() { f = vec4(gl_FragCoord.xy / 512.0, 0.5, 1.0); }
