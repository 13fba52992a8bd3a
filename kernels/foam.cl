/* Foam from the folding of the whole surface (MATH.md §Foam, whitecap/foam.py): every cascade's strain
   summed at cascade 0's grid points (foam.h), its Jacobian's breaking source held by the history with decay. */
#include "evolve.h"
#include "foam.h"
#include "normals.h"

/* (A, B, C, D) of one cascade at its texels (iy, ix) and (iy, ix + 1): the horizontal part of the
   displacement's gradient (normals.h), which the lanes of one evaluation hold side by side. */
inline void strain_pair(__global const float* fields, __constant int* slots, int iy, int ix, float chop,
                        float spacing, int spectral, float4* at, float4* next) {
    gradient g = surface_gradient(fields, slots, iy, ix, chop, spacing, spectral);
#if WC_LANES == 1
    gradient h = surface_gradient(fields, slots, iy, (ix + 1) & (WC_N - 1), chop, spacing, spectral);
    *at = g.scale * (float4)(g.dx.x, g.dy.y, g.dx.y, g.dy.x);
    *next = h.scale * (float4)(h.dx.x, h.dy.y, h.dx.y, h.dy.x);
#else
    *at = g.scale * (float4)(g.dx.x.s0, g.dy.y.s0, g.dx.y.s0, g.dy.x.s0);
    *next = g.scale * (float4)(g.dx.x.s1, g.dy.y.s1, g.dx.y.s1, g.dy.x.s1);
#endif
}

/* One cascade's strain, bilinear at cascade 0's grid point (ix, iy) = its texel (ix, iy) * ratio (exactly
   the texel for cascade 0). */
inline float4 cascade_strain(__global const float* fields, __constant int* slots, cascade_grid grid, int ix, int iy,
                             float chop, int spectral) {
    int mask = WC_N - 1;
    double u = fmod(ix * grid.ratio, (double)WC_N), v = fmod(iy * grid.ratio, (double)WC_N);
    int i0 = (int)u, j0 = (int)v;
    float fu = (float)(u - i0), fv = (float)(v - j0);
    float4 a, b, c, d;
    strain_pair(fields, slots, j0, i0, chop, grid.spacing, spectral, &a, &b);
    strain_pair(fields, slots, (j0 + 1) & mask, i0, chop, grid.spacing, spectral, &c, &d);
    return mix(mix(a, b, fu), mix(c, d, fu), fv);
}

/* The strain of cascades first ... first + count - 1 (fields: theirs, cascade_stride floats apart),
   summed finest first into strain, added to what it holds unless `fresh`. Global size (N, N). */
__kernel void summed_strain(__global const float* fields, const int cascade_stride, __constant cascade_grid* grids,
                            const int first, const int count, __constant int* slots, const float chop,
                            const int spectral, const int fresh, __global float* strain) {
    int ix = get_global_id(0), iy = get_global_id(1);
    size_t i = (size_t)iy * WC_N + ix, plane = (size_t)WC_N * WC_N;
    float4 s = fresh ? (float4)(0.0f)
                     : (float4)(strain[i], strain[i + plane], strain[i + 2 * plane], strain[i + 3 * plane]);
    for (int c = count - 1; c >= 0; --c) {
        __global const float* own = fields + (size_t)c * cascade_stride;
        float4 here = cascade_strain(own, slots, grids[first + c], ix, iy, chop, spectral);
        s += here;
    }
    strain[i] = s.x;
    strain[i + plane] = s.y;
    strain[i + 2 * plane] = s.z;
    strain[i + 3 * plane] = s.w;
}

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
