/* The requested outputs of one cascade from its transformed fields. Global size (N, N).
   Layouts: height, jacobian, foam (N, N); displacement (N, N, 3) = (chop Dx, chop Dy, h); normal (N, N, 3). */
#include "complex.h"

#define WC_HEIGHT 1
#define WC_DISPLACEMENT 2
#define WC_NORMAL 4
#define WC_JACOBIAN 8
#define WC_FOAM 16

inline void store3(__global float* out, int i, float3 v) {
    out[3 * i] = v.x;
    out[3 * i + 1] = v.y;
    out[3 * i + 2] = v.z;
}

/* mix = (a_t, w0, w1): foam = a_t (w0 F0 + w1 F1) + (1 - a_t) s(J(t)). */
__kernel void assemble_surface(__global const cfloat* planes, __constant int* slots, const float chop,
                               const float spacing, const int spectral, const int outputs, const float2 range,
                               const float4 mix, __global const float* history0, __global const float* history1,
                               __global float* height, __global float* displacement, __global float* normal,
                               __global float* jacobian, __global float* foam) {
    int ix = get_global_id(0), iy = get_global_id(1), i = iy * WC_N + ix;
    float h = field_at(planes, slots, 0, i);
    if (outputs & WC_HEIGHT) height[i] = h;
    if (outputs & WC_DISPLACEMENT)
        store3(displacement, i, (float3)(chop * field_at(planes, slots, 1, i), chop * field_at(planes, slots, 2, i), h));
    if (!(outputs & (WC_NORMAL | WC_JACOBIAN | WC_FOAM))) return;
    tangents t = surface_tangents(planes, slots, ix, iy, chop, spacing, spectral);
    if (outputs & WC_NORMAL) store3(normal, i, normalize(cross(t.tx, t.ty)));
    float j = jacobian_of(t);
    if (outputs & WC_JACOBIAN) jacobian[i] = j;
    if (outputs & WC_FOAM) {
        float history = mix.y * history0[i] + mix.z * history1[i];
        foam[i] = mix.x * history + (1.0f - mix.x) * foam_source(j, range);
    }
}
