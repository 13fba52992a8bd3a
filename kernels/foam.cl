/* Foam from the folding of the whole surface (MATH.md §Foam, whitecap/foam.py): every cascade's strain
   summed at cascade 0's grid points, its Jacobian's breaking source held by the history with decay.
   strain: 4 planes of N * N floats over cascade 0's grid, A = sum tx.x - 1, B = sum ty.y - 1,
   C = sum tx.y, D = sum ty.x (the tangents' horizontal parts, normals.cl). */
#include "complex.h"

/* One real field of planes at a grid point, or 0 where the slot is absent (one lane). */
inline float field_value(__global const cfloat* planes, __constant int* slots, int code, int iy, int ix) {
    int slot = slots[code];
    if (slot < 0) return 0.0f;
    size_t at = ((size_t)(slot >> 1) * WC_N + (iy & (WC_N - 1))) * WC_N + (ix & (WC_N - 1));
    return ((__global const float*)planes)[2 * at + (slot & 1)];
}

/* (tx.x - 1, ty.y - 1, tx.y, ty.x) of one cascade at its own grid point (iy, ix). */
inline float4 strain_at(__global const cfloat* planes, __constant int* slots, int iy, int ix, float chop,
                        float spacing, int spectral) {
    if (spectral) {
        float dxy = field_value(planes, slots, 7, iy, ix);
        return chop * (float4)(field_value(planes, slots, 5, iy, ix), field_value(planes, slots, 6, iy, ix), dxy, dxy);
    }
    float scale = 0.5f * chop / spacing;
    return scale * (float4)(field_value(planes, slots, 1, iy, ix + 1) - field_value(planes, slots, 1, iy, ix - 1),
                            field_value(planes, slots, 2, iy + 1, ix) - field_value(planes, slots, 2, iy - 1, ix),
                            field_value(planes, slots, 2, iy, ix + 1) - field_value(planes, slots, 2, iy, ix - 1),
                            field_value(planes, slots, 1, iy + 1, ix) - field_value(planes, slots, 1, iy - 1, ix));
}

/* This cascade's strain, bilinear at cascade 0's grid point (ix, iy) = its texel (ix, iy) * ratio
   (ratio = patch_0 / patch_c; exactly 1 for cascade 0), written (first) or added into strain.
   Global size (N, N). */
__kernel void add_cascade_strain(__global const cfloat* planes, __constant int* slots, const float chop,
                                 const float spacing, const int spectral, const double ratio, const int first,
                                 __global float* strain) {
    int ix = get_global_id(0), iy = get_global_id(1), mask = WC_N - 1;
    double u = fmod(ix * ratio, (double)WC_N), v = fmod(iy * ratio, (double)WC_N);
    int i0 = (int)u, j0 = (int)v;
    float fu = (float)(u - i0), fv = (float)(v - j0);
    float4 top = mix(strain_at(planes, slots, j0, i0, chop, spacing, spectral),
                     strain_at(planes, slots, j0, (i0 + 1) & mask, chop, spacing, spectral), fu);
    float4 bottom = mix(strain_at(planes, slots, (j0 + 1) & mask, i0, chop, spacing, spectral),
                        strain_at(planes, slots, (j0 + 1) & mask, (i0 + 1) & mask, chop, spacing, spectral), fu);
    float4 s = mix(top, bottom, fv);
    size_t i = (size_t)iy * WC_N + ix, plane = (size_t)WC_N * WC_N;
    if (!first) s += (float4)(strain[i], strain[i + plane], strain[i + 2 * plane], strain[i + 3 * plane]);
    strain[i] = s.x;
    strain[i + plane] = s.y;
    strain[i + 2 * plane] = s.z;
    strain[i + 3 * plane] = s.w;
}

/* J = (1 + A)(1 + B) - C D of the whole surface at lanes i ... */
inline real whole_jacobian(__global const float* strain, int i) {
    size_t plane = (size_t)WC_N * WC_N;
    real a = vload_real(0, strain + i), b = vload_real(0, strain + plane + i);
    return (1.0f + a) * (1.0f + b) - vload_real(0, strain + 2 * plane + i) * vload_real(0, strain + 3 * plane + i);
}

/* range = (threshold, ramp): 0 above the threshold, 1 from ramp below it. */
inline real breaking(real jacobian, float2 range) { return clamp((range.x - jacobian) / range.y, 0.0f, 1.0f); }

/* modes[c]: 0 skip, 1 continue F = max(a F, s), 2 restart F = s. Global size (N / WC_LANES, N). */
__kernel void accumulate_foam(__global const float* strain, const float2 range, const float decay, const int2 modes,
                              __global float* history0, __global float* history1) {
    int i = get_global_id(1) * WC_N + get_global_id(0) * WC_LANES;
    real source = breaking(whole_jacobian(strain, i), range);
    if (modes.x)
        vstore_real(modes.x == 1 ? fmax(decay * vload_real(0, history0 + i), source) : source, 0, history0 + i);
    if (modes.y)
        vstore_real(modes.y == 1 ? fmax(decay * vload_real(0, history1 + i), source) : source, 0, history1 + i);
}
