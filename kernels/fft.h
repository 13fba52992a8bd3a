/* The unnormalised inverse DFT of one line of WC_N cvec in local memory, loaded in bit-reversed order:
   radix-2 decimation in time, two stages at a time (spans s and 2s) from span 1, or from span 2 after a
   first radix-2 stage when log2 N is odd. twiddle[j] = e^{2 pi i j / N}. Both FFT strategies run these
   butterflies: fft_lanes.cl one work-item per line (of WC_LANES lines in lanes), fft_groups.cl a
   work-group per line, each item taking every `step`-th butterfly from `first`, with WC_FFT_SYNC()
   (a local barrier) between stages. Compile-time: WC_N (a power of two), WC_LOG2N. */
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
inline void radix2_butterfly(__local cvec* x, int b) {
    cvec a0 = x[2 * b], a1 = x[2 * b + 1];
    x[2 * b] = cvec_add(a0, a1);
    x[2 * b + 1] = cvec_sub(a0, a1);
}

/* Butterfly b (< N / 4) of the stages of spans s and 2s: e^{i pi k / s} and e^{i pi k / 2s} on the
   elements k, k + s, k + 2s, k + 3s of its block of 4s. */
inline void radix4_butterfly(__local cvec* x, __global const cfloat* twiddle, int b, int span) {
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

/* This work-item's share (butterflies first, first + step, ...) of the transform of line x. */
inline void inverse_fft(__local cvec* x, __global const cfloat* twiddle, int first, int step) {
    int span = 1;
    if (WC_LOG2N & 1) {
        for (int b = first; b < WC_N / 2; b += step) radix2_butterfly(x, b);
        WC_FFT_SYNC();
        span = 2;
    }
    for (; span < WC_N; span *= 4) {
        for (int b = first; b < WC_N / 4; b += step) radix4_butterfly(x, twiddle, b, span);
        WC_FFT_SYNC();
    }
}

#endif
