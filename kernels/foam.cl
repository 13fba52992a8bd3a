/* Foam: the Jacobian source accumulated on the time lattice with exponential decay (whitecap/foam.py). */
#include "complex.h"

inline real foam_source(real jacobian, float2 range /* (threshold, saturation) */) {
    return clamp((range.x - jacobian) / (range.x - range.y), 0.0f, 1.0f);
}

/* modes[c]: 0 skip, 1 continue F = a F + (1 - a) s, 2 restart F = (1 - a) s. Global size (N / WC_LANES, N). */
__kernel void accumulate_foam(__global const cfloat* planes, __constant int* slots, const float chop,
                              const float spacing, const int spectral, const float2 range, const float decay,
                              const int2 modes, __global float* history0, __global float* history1) {
    int x = get_global_id(0) * WC_LANES, iy = get_global_id(1), i = iy * WC_N + x;
    real jacobian = jacobian_of(surface_tangents(planes, slots, iy, x, chop, spacing, spectral));
    real source = (1.0f - decay) * foam_source(jacobian, range);
    if (modes.x) vstore_real((modes.x == 1 ? decay * vload_real(0, history0 + i) : 0.0f) + source, 0, history0 + i);
    if (modes.y) vstore_real((modes.y == 1 ? decay * vload_real(0, history1 + i) : 0.0f) + source, 0, history1 + i);
}
