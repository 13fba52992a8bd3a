/* The unnormalised inverse DFT of one line of WC_N cvec in local memory, loaded in bit-reversed order:
   radix-2 decimation in time, its stages fused in passes over the line. Both FFT strategies run these
   butterflies: fft_lanes.cl one work-item per line (of WC_LANES lines in lanes), three stages a pass (spans s,
   2s, 4s, the 8 elements in registers) after the one or two stages that make log2 N a multiple of 3;
   fft_groups.cl a work-group per line, two stages a pass, each item taking every `step`-th butterfly from
   `first`, with WC_FFT_SYNC() (a local barrier) between passes. twiddle[j] = e^{2 pi i j / N}.
   Compile-time: WC_N (a power of two), WC_LOG2N. */
#ifndef WHITECAP_FFT_H
#define WHITECAP_FFT_H
#include "complex.h"

#ifndef WC_FFT_SYNC
#define WC_FFT_SYNC()
#endif

/* The low WC_LOG2N bits of i reversed, by swapping halves of ever larger blocks of bits. */
inline int bit_reversed(int i) {
    uint r = (uint)i;
    r = ((r >> 1) & 0x55555555u) | ((r & 0x55555555u) << 1);
    r = ((r >> 2) & 0x33333333u) | ((r & 0x33333333u) << 2);
    r = ((r >> 4) & 0x0f0f0f0fu) | ((r & 0x0f0f0f0fu) << 4);
    r = ((r >> 8) & 0x00ff00ffu) | ((r & 0x00ff00ffu) << 8);
    r = (r >> 16) | (r << 16);
    return (int)(r >> (32 - WC_LOG2N));
}

/* Butterfly b (< N / 2) of the first radix-2 stage: no twiddles. */
WC_INLINE void radix2_butterfly(__local cvec* x, int b) {
    cvec a0 = x[2 * b], a1 = x[2 * b + 1];
    x[2 * b] = cvec_add(a0, a1);
    x[2 * b + 1] = cvec_sub(a0, a1);
}

/* Butterfly b (< N / 4) of the stages of spans s and 2s: e^{i pi k / s} and e^{i pi k / 2s} on the
   elements k, k + s, k + 2s, k + 3s of its block of 4s. */
WC_INLINE void radix4_butterfly(__local cvec* x, __global const cfloat* twiddle, int b, int span) {
    int k = b & (span - 1), block = (b - k) << 2;
    cfloat w1 = twiddle[k * (WC_N / (2 * span))], w2 = twiddle[k * (WC_N / (4 * span))];
    __local cvec* p = x + block + k;
    cvec a1 = cvec_scale(p[span], w1), a3 = cvec_scale(p[3 * span], w1);
    cvec y0 = cvec_add(p[0], a1), y1 = cvec_sub(p[0], a1);
    cvec y2 = cvec_scale(cvec_add(p[2 * span], a3), w2);
    cvec y3 = cvec_mul_i(cvec_scale(cvec_sub(p[2 * span], a3), w2));
    p[0] = cvec_add(y0, y2);
    p[span] = cvec_add(y1, y3);
    p[2 * span] = cvec_sub(y0, y2);
    p[3 * span] = cvec_sub(y1, y3);
}

/* Butterfly b (< N / 8) of the stages of spans s, 2s and 4s on the elements k + j s, j = 0 ... 7, of its block
   of 8s: e^{i pi k / s}, then e^{i pi k / 2s} (times i for odd j), then e^{i pi (k + j s) / 4s}. */
WC_INLINE void radix8_butterfly(__local cvec* x, __global const cfloat* twiddle, int b, int span) {
    int k = b & (span - 1), block = (b - k) << 3;
    cfloat w1 = twiddle[k * (WC_N / (2 * span))], w2 = twiddle[k * (WC_N / (4 * span))];
    __local cvec* p = x + block + k;
    cvec a[8]; /* in registers: every loop unrolled */
#pragma unroll
    for (int j = 0; j < 8; ++j) a[j] = p[j * span];
#pragma unroll
    for (int j = 0; j < 8; j += 2) {
        cvec t = cvec_scale(a[j + 1], w1);
        a[j + 1] = cvec_sub(a[j], t);
        a[j] = cvec_add(a[j], t);
    }
#pragma unroll
    for (int i = 0; i < 4; ++i) {
        int j = (i & 1) + 4 * (i >> 1); /* 0, 1, 4, 5 */
        cvec t = cvec_scale(a[j + 2], w2);
        if (j & 1) t = cvec_mul_i(t);
        a[j + 2] = cvec_sub(a[j], t);
        a[j] = cvec_add(a[j], t);
    }
#pragma unroll
    for (int j = 0; j < 4; ++j) {
        cvec t = cvec_scale(a[j + 4], twiddle[(k + j * span) * (WC_N / (8 * span))]);
        a[j + 4] = cvec_sub(a[j], t);
        a[j] = cvec_add(a[j], t);
    }
#pragma unroll
    for (int j = 0; j < 8; ++j) p[j * span] = a[j];
}

/* One pass over the line: this work-item's share (butterflies first, first + step, ...) of its stages. */
inline void radix2_pass(__local cvec* x, int first, int step) {
    for (int b = first; b < WC_N / 2; b += step) radix2_butterfly(x, b);
    WC_FFT_SYNC();
}

inline void radix4_pass(__local cvec* x, __global const cfloat* twiddle, int span, int first, int step) {
    for (int b = first; b < WC_N / 4; b += step) radix4_butterfly(x, twiddle, b, span);
    WC_FFT_SYNC();
}

inline void radix8_pass(__local cvec* x, __global const cfloat* twiddle, int span, int first, int step) {
    for (int b = first; b < WC_N / 8; b += step) radix8_butterfly(x, twiddle, b, span);
    WC_FFT_SYNC();
}

/* This work-item's share of the transform of line x. */
inline void inverse_fft(__local cvec* x, __global const cfloat* twiddle, int first, int step) {
    int span = 1;
#if WC_LANES == 8
#if WC_LOG2N % 3 == 1
    radix2_pass(x, first, step);
    span = 2;
#elif WC_LOG2N % 3 == 2
    radix4_pass(x, twiddle, 1, first, step);
    span = 4;
#endif
    for (; span < WC_N; span *= 8) radix8_pass(x, twiddle, span, first, step);
#else
    if (WC_LOG2N & 1) {
        radix2_pass(x, first, step);
        span = 2;
    }
    for (; span < WC_N; span *= 4) radix4_pass(x, twiddle, span, first, step);
#endif
}

#endif
