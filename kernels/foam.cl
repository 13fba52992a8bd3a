/* Foam: the Jacobian source accumulated on the time lattice with exponential decay (whitecap/foam.py). */
#include "complex.h"

inline float foam_source(float jacobian, float2 range /* (threshold, saturation) */) {
    return clamp((range.x - jacobian) / (range.x - range.y), 0.0f, 1.0f);
}

/* modes[c]: 0 skip, 1 continue F = a F + (1 - a) s, 2 restart F = (1 - a) s. Global size (N, N). */
__kernel void accumulate_foam(__global const cfloat* planes, __constant int* slots, const float chop,
                              const float spacing, const int spectral, const float2 range, const float decay,
                              const int2 modes, __global float* history0, __global float* history1) {
    int ix = get_global_id(0), iy = get_global_id(1), i = iy * WC_N + ix;
    float source = (1.0f - decay) * foam_source(
        jacobian_of(surface_tangents(planes, slots, ix, iy, chop, spacing, spectral)), range);
    if (modes.x) history0[i] = (modes.x == 1 ? decay * history0[i] : 0.0f) + source;
    if (modes.y) history1[i] = (modes.y == 1 ? decay * history1[i] : 0.0f) + source;
}
