#version 450 core
// All peel layers in one pass: every fragment inserts its depth into the pixel's K nearest
// (a K-buffer of uint depth bits, kept sorted by an atomic-min cascade: each slot keeps the
// smaller value and the larger moves on). Positive floats order like their bits.
layout(r32ui, binding = 0) uniform coherent uimage2DArray u_kbuf;
uniform int u_layers;
void main() {
    uint v = floatBitsToUint(gl_FragCoord.z);
    ivec2 p = ivec2(gl_FragCoord.xy);
    for (int k = 0; k < 6; ++k) {
        if (k >= u_layers) break;
        uint old = imageAtomicMin(u_kbuf, ivec3(p, k), v);
        if (old == 0xffffffffu) break;
        v = max(old, v);
    }
}
