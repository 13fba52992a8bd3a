/* Inverse FFT of the packed spectra: one work-group per line, the line held in local memory.
   Pass 1 (rows) evolves h~(k, t) as it loads; pass 2 (columns) finishes in place.
   Compile-time: WC_N (a power of two), WC_LOG2N, WC_WG work-items, WC_BPW = WC_N / (2 WC_WG). */
#include "complex.h"

/* Stockham radix-2, unnormalised inverse; twiddle[j] = e^{+2 pi i j / N}, j < N/2. */
inline void inverse_fft_line(__local cfloat* line, __global const cfloat* twiddle, int lid) {
    for (int s = 0; s < WC_LOG2N; ++s) {
        int span = 1 << s;
        cfloat a[WC_BPW], b[WC_BPW];
        for (int q = 0; q < WC_BPW; ++q) {
            int j = lid + q * WC_WG;
            a[q] = line[j];
            b[q] = line[j + WC_N / 2];
        }
        barrier(CLK_LOCAL_MEM_FENCE);
        for (int q = 0; q < WC_BPW; ++q) {
            int j = lid + q * WC_WG;
            int k = j & (span - 1);
            cfloat bw = cmul(b[q], twiddle[k << (WC_LOG2N - 1 - s)]);
            int out = ((j - k) << 1) + k;
            line[out] = a[q] + bw;
            line[out + span] = a[q] - bw;
        }
        barrier(CLK_LOCAL_MEM_FENCE);
    }
}

/* planes: (P, N, N) complex, plane p = the pair of fields codes[p]. Global size (WC_WG, N), one row
   per work-group; h~(k, t) is evolved once per wave vector and reused for every plane. */
__kernel __attribute__((reqd_work_group_size(WC_WG, 1, 1)))
void inverse_fft_rows_evolved(__global const float4* h0, __global const double* omega, const double t,
                              const float dk, const int planes_count, __constant int2* codes,
                              __global const cfloat* twiddle, __global cfloat* planes) {
    __local cfloat line[WC_N];
    cfloat height[2 * WC_BPW];
    int lid = get_local_id(0), iy = get_group_id(1);
    float ky = wave_number(iy, dk);
    for (int q = 0; q < 2 * WC_BPW; ++q) {
        int i = iy * WC_N + lid + q * WC_WG;
        height[q] = evolved_height(h0[i], omega[i], t);
    }
    for (int p = 0; p < planes_count; ++p) {
        int2 code = codes[p];
        for (int q = 0; q < 2 * WC_BPW; ++q) {
            int ix = lid + q * WC_WG;
            line[ix] = packed_spectrum(code, height[q], wave_number(ix, dk), ky);
        }
        barrier(CLK_LOCAL_MEM_FENCE);
        inverse_fft_line(line, twiddle, lid);
        __global cfloat* row = planes + ((size_t)p * WC_N + iy) * WC_N;
        for (int ix = lid; ix < WC_N; ix += WC_WG) row[ix] = line[ix];
        barrier(CLK_LOCAL_MEM_FENCE);
    }
}

__kernel __attribute__((reqd_work_group_size(WC_WG, 1, 1)))
void inverse_fft_columns(__global cfloat* planes, __global const cfloat* twiddle) {
    __local cfloat line[WC_N];
    int lid = get_local_id(0), ix = get_group_id(1), p = get_group_id(2);
    __global cfloat* column = planes + (size_t)p * WC_N * WC_N + ix;
    for (int iy = lid; iy < WC_N; iy += WC_WG) line[iy] = column[iy * WC_N];
    barrier(CLK_LOCAL_MEM_FENCE);
    inverse_fft_line(line, twiddle, lid);
    for (int iy = lid; iy < WC_N; iy += WC_WG) column[iy * WC_N] = line[iy];
}
