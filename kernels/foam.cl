/* Foam from the folding of the whole surface (MATH.md §Foam, whitecap/foam.py): every cascade's strain
   summed at cascade 0's grid points (foam.h), its Jacobian's breaking source held by the history with decay.
   Each cascade's strain is made once at its own texels (texel_strain), then resampled (summed_strain). */
#include "evolve.h"
#include "foam.h"
#include "normals.h"

/* (A, B, C, D) of cascades first ... first + count - 1 at their own texels, the horizontal part of the
   displacement's gradient (normals.h): 4 planes of N * N floats per cascade in texels. Global size
   (N / WC_LANES, N, count). */
__kernel WC_TEXELS
void texel_strain(__global const float* fields, const int cascade_stride, __constant cascade_grid* grids,
                  const int first, __constant int* slots, const float chop, const int spectral,
                  __global float* texels) {
    int x = get_global_id(0) * WC_LANES, iy = get_global_id(1), c = get_global_id(2);
    size_t plane = (size_t)WC_N * WC_N;
    gradient g = surface_gradient(fields + (size_t)c * cascade_stride, slots, iy, x, chop, grids[first + c].spacing,
                                  spectral);
    __global float* out = texels + 4 * plane * c + (size_t)iy * WC_N + x;
    vstore_real(g.scale * g.dx.x, 0, out);
    vstore_real(g.scale * g.dy.y, 0, out + plane);
    vstore_real(g.scale * g.dx.y, 0, out + 2 * plane);
    vstore_real(g.scale * g.dy.x, 0, out + 3 * plane);
}

/* x mod N for x >= 0, exactly as fmod (every step is exact in double), in plain operations (a truncation is
   the floor of x >= 0), which PoCL's CPU device inlines where it would call its floor and fmod. */
inline double wrapped(double x) { return x - WC_N * (double)(long)(x * (1.0 / WC_N)); }

inline float4 lerp4(float4 a, float4 b, float t) { return a + (b - a) * t; }

inline float4 texel_of(__global const float* planes, int iy, int ix) {
    size_t i = (size_t)iy * WC_N + ix, plane = (size_t)WC_N * WC_N;
    return (float4)(planes[i], planes[i + plane], planes[i + 2 * plane], planes[i + 3 * plane]);
}

/* A cascade's strain (its texel planes), bilinear at cascade 0's grid point (ix, iy) = its texel (ix, iy) * ratio. */
inline float4 resampled(__global const float* planes, double ratio, int ix, int iy) {
    int mask = WC_N - 1;
    double u = wrapped(ix * ratio), v = wrapped(iy * ratio);
    int i0 = (int)u, j0 = (int)v, i1 = (i0 + 1) & mask, j1 = (j0 + 1) & mask;
    float fu = (float)(u - i0), fv = (float)(v - j0);
    return lerp4(lerp4(texel_of(planes, j0, i0), texel_of(planes, j0, i1), fu),
                 lerp4(texel_of(planes, j1, i0), texel_of(planes, j1, i1), fu), fv);
}

/* The texel strain of cascades first ... first + count - 1 (texels, as texel_strain wrote it) at cascade 0's
   grid points, summed finest first into strain, added to what it holds unless `fresh`. A cascade on cascade 0's
   own grid (ratio 1) is its texels, bit for bit. Global size (N / WC_LANES, N). */
__kernel WC_TEXELS
void summed_strain(__global const float* texels, __constant cascade_grid* grids, const int first,
                   const int count, const int fresh, __global float* strain) {
    int x = get_global_id(0) * WC_LANES, iy = get_global_id(1);
    size_t i = (size_t)iy * WC_N + x, plane = (size_t)WC_N * WC_N;
    real sum[4];
    for (int p = 0; p < 4; ++p) sum[p] = fresh ? (real)(0.0f) : vload_real(0, strain + i + p * plane);
    for (int c = count - 1; c >= 0; --c) {
        __global const float* planes = texels + 4 * plane * c;
        double ratio = grids[first + c].ratio;
        if (ratio == 1.0) {
            for (int p = 0; p < 4; ++p) sum[p] += vload_real(0, planes + i + p * plane);
            continue;
        }
        float lanes[4][WC_LANES];
        for (int l = 0; l < WC_LANES; ++l) {
            float4 here = resampled(planes, ratio, x + l, iy);
            lanes[0][l] = here.x;
            lanes[1][l] = here.y;
            lanes[2][l] = here.z;
            lanes[3][l] = here.w;
        }
        for (int p = 0; p < 4; ++p) sum[p] += vload_real(0, lanes[p]);
    }
    for (int p = 0; p < 4; ++p) vstore_real(sum[p], 0, strain + i + p * plane);
}

/* modes[c]: 0 skip, 1 continue F = max(a F, s), 2 restart F = s. Global size (N / WC_LANES, N). */
__kernel WC_TEXELS
void accumulate_foam(__global const float* strain, const float2 range, const float decay, const int2 modes,
                     __global float* history0, __global float* history1) {
    int i = get_global_id(1) * WC_N + get_global_id(0) * WC_LANES;
    real source = breaking(whole_jacobian(strain, i), range);
    if (modes.x)
        vstore_real(modes.x == 1 ? fmax_real(decay * vload_real(0, history0 + i), source) : source, 0, history0 + i);
    if (modes.y)
        vstore_real(modes.y == 1 ? fmax_real(decay * vload_real(0, history1 + i), source) : source, 0, history1 + i);
}
