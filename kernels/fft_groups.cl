/* Inverse FFT of the packed spectra for GPUs: one work-group per line, the line held in local memory.
   Pass 1 (rows) evolves h~(k, t) as it loads; pass 2 (columns) finishes in place.
   Compile-time: WC_N (a power of two), WC_LOG2N, WC_WG work-items per line, WC_BPW = WC_N / (4 WC_WG),
   WC_COLUMNS lines per work-group of the column pass. */
#include "complex.h"

/* One Stockham stage of radix 2 over spans 1 (odd log2 N only): no twiddles. */
inline void radix2_first_stage(__local cfloat* line, int lid) {
    cfloat a[2 * WC_BPW], b[2 * WC_BPW];
    for (int q = 0; q < 2 * WC_BPW; ++q) {
        int j = lid + q * WC_WG;
        a[q] = line[j];
        b[q] = line[j + WC_N / 2];
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int q = 0; q < 2 * WC_BPW; ++q) {
        int j = lid + q * WC_WG;
        line[2 * j] = a[q] + b[q];
        line[2 * j + 1] = a[q] - b[q];
    }
    barrier(CLK_LOCAL_MEM_FENCE);
}

/* One Stockham stage of radix 4 over spans `span`: y[(j/span) 4 span + k + r span] =
   sum_m a_m w^{mk} i^{rm}, a_m = x[j + m N/4], w = e^{2 pi i / (4 span)}; twiddle[j] = e^{2 pi i j / N}. */
inline void radix4_stage(__local cfloat* line, __global const cfloat* twiddle, int lid, int span, int log_span) {
    cfloat a[4][WC_BPW];
    for (int q = 0; q < WC_BPW; ++q) {
        int j = lid + q * WC_WG;
        for (int m = 0; m < 4; ++m) a[m][q] = line[j + m * (WC_N / 4)];
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    for (int q = 0; q < WC_BPW; ++q) {
        int j = lid + q * WC_WG;
        int k = j & (span - 1);
        int step = k << (WC_LOG2N - 2 - log_span); /* k N / (4 span) */
        cfloat a1 = cmul(a[1][q], twiddle[step]), a2 = cmul(a[2][q], twiddle[2 * step]);
        cfloat a3 = cmul(a[3][q], twiddle[3 * step]);
        cfloat b0 = a[0][q] + a2, b1 = a[0][q] - a2, b2 = a1 + a3, b3 = cmul_i(a1 - a3);
        int out = ((j - k) << 2) + k;
        line[out] = b0 + b2;
        line[out + span] = b1 + b3;
        line[out + 2 * span] = b0 - b2;
        line[out + 3 * span] = b1 - b3;
    }
    barrier(CLK_LOCAL_MEM_FENCE);
}

/* Unnormalised inverse DFT of one line in place: radix 2 once when log2 N is odd, then radix 4. */
inline void inverse_fft_line(__local cfloat* line, __global const cfloat* twiddle, int lid) {
    int log_span = WC_LOG2N & 1;
    if (log_span) radix2_first_stage(line, lid);
    for (; log_span < WC_LOG2N; log_span += 2) radix4_stage(line, twiddle, lid, 1 << log_span, log_span);
}

/* planes: (P, N, N) complex, plane p = the pair of fields of weights[p]. Global size (WC_WG, N), one
   row per work-group; h~(k, t) and the multiplier basis are made once per wave vector for every plane. */
__kernel __attribute__((reqd_work_group_size(WC_WG, 1, 1)))
void inverse_fft_rows_evolved(__global const float4* h0, __global const double* omega, const double t,
                              const float dk, const int planes_count, __constant float16* weights,
                              __global const cfloat* twiddle, __global cfloat* planes) {
    __local cfloat line[WC_N];
    cvec height[4 * WC_BPW];
    multiplier_basis basis[4 * WC_BPW];
    int lid = get_local_id(0), iy = get_group_id(1);
    float ky = wave_number(iy, dk);
    for (int q = 0; q < 4 * WC_BPW; ++q) {
        int ix = lid + q * WC_WG, i = iy * WC_N + ix;
        float4 h = h0[i];
        height[q] = evolved_height(cvec_of(h.x, h.y), cvec_of(h.z, h.w), omega[i], t);
        basis[q] = multiplier_basis_at(wave_number(ix, dk), ky);
    }
    for (int p = 0; p < planes_count; ++p) {
        float16 w = weights[p];
        for (int q = 0; q < 4 * WC_BPW; ++q) {
            cvec v = packed_spectrum(w, basis[q], height[q]);
            line[lid + q * WC_WG] = (cfloat)(v.re, v.im);
        }
        barrier(CLK_LOCAL_MEM_FENCE);
        inverse_fft_line(line, twiddle, lid);
        __global cfloat* row = planes + ((size_t)p * WC_N + iy) * WC_N;
        for (int ix = lid; ix < WC_N; ix += WC_WG) row[ix] = line[ix];
        barrier(CLK_LOCAL_MEM_FENCE);
    }
}

/* WC_COLUMNS adjacent columns per work-group, the column index fastest (dimension 0), so each load
   of a row of the batch is contiguous. Global size (WC_COLUMNS * N / WC_COLUMNS, WC_WG, P). */
__kernel __attribute__((reqd_work_group_size(WC_COLUMNS, WC_WG, 1)))
void inverse_fft_columns(__global cfloat* planes, __global const cfloat* twiddle) {
    __local cfloat lines[WC_COLUMNS][WC_N];
    int c = get_local_id(0), lid = get_local_id(1), ix = get_global_id(0), p = get_group_id(2);
    __local cfloat* line = lines[c];
    __global cfloat* column = planes + (size_t)p * WC_N * WC_N + ix;
    for (int iy = lid; iy < WC_N; iy += WC_WG) line[iy] = column[iy * WC_N];
    barrier(CLK_LOCAL_MEM_FENCE);
    inverse_fft_line(line, twiddle, lid);
    for (int iy = lid; iy < WC_N; iy += WC_WG) column[iy * WC_N] = line[iy];
}
