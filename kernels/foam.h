/* The whole surface's breaking source (MATH.md §Foam): strain holds 4 planes of N * N floats over cascade 0's
   grid, A = sum dDx/dx, B = sum dDy/dy, C = sum dDx/dy, D = sum dDy/dx (chop times, over the cascades). */
#ifndef WHITECAP_FOAM_H
#define WHITECAP_FOAM_H
#include "complex.h"

/* J = (1 + A)(1 + B) - C D of the whole surface at lanes i ... */
WC_INLINE real whole_jacobian(__global const float* strain, int i) {
    size_t plane = (size_t)WC_N * WC_N;
    real a = vload_real(0, strain + i), b = vload_real(0, strain + plane + i);
    return (1.0f + a) * (1.0f + b) - vload_real(0, strain + 2 * plane + i) * vload_real(0, strain + 3 * plane + i);
}

/* range = (threshold, ramp): 0 above the threshold, 1 from ramp below it. */
WC_INLINE real breaking(real jacobian, float2 range) { return clamp_real((range.x - jacobian) / range.y, 0.0f, 1.0f); }

#endif
