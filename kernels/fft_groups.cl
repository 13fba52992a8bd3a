/* Inverse FFT of the packed spectra for GPUs: one work-group per line, the line held in local memory and its
   butterflies (fft.h) shared among the group's items. Pass 1 (rows) evolves h~(k, t) as it loads; pass 2
   (columns) writes the real fields (fields.h). Every pass runs over cascades first ... first + count - 1 (the
   last global dimension). Compile-time: WC_N (a power of two), WC_LOG2N, WC_LANES (1), WC_WG work-items per
   line, WC_COLUMNS lines per work-group of the column pass. */
#define WC_FFT_SYNC() barrier(CLK_LOCAL_MEM_FENCE)
#include "evolve.h"
#include "fft.h"

#if WC_LANES != 1
#error "fft_groups.cl is written for one lane"
#endif

/* spectrum: (P, N, N) complex per cascade, plane p = the pair of fields of weights[p]. Global size
   (WC_WG, N, count), one row per work-group. */
__kernel __attribute__((reqd_work_group_size(WC_WG, 1, 1)))
void inverse_fft_rows_evolved(__global const float* h0, __global const double* omega, const double t,
                              __constant cascade_grid* grids, const int first, const int planes_count,
                              __constant float16* weights, __global const cfloat* twiddle,
                              __global cfloat* spectrum) {
    __local cvec line[WC_N];
    cvec height[WC_N / WC_WG];
    float inv_k[WC_N / WC_WG]; /* what every plane shares: h~, 1 / |k|, the bit-reversed position */
    int at[WC_N / WC_WG];
    int lid = get_local_id(0), iy = get_group_id(1), c = get_global_id(2);
    if (wave_index_size(iy) > grids[first + c].reach) return; /* the column pass takes this row as zero */
    float dk = grids[first + c].dk, ky = wave_number(iy, dk);
    size_t row = (size_t)(first + c) * WC_N * WC_N + (size_t)iy * WC_N;
    for (int q = 0; q < WC_N / WC_WG; ++q) {
        int ix = lid + q * WC_WG;
        height[q] = evolved_height_at(h0, omega, row + ix, t);
        inv_k[q] = inverse_wavenumber(wave_number(ix, dk), ky);
        at[q] = bit_reversed(ix);
    }
    spectrum += ((size_t)c * planes_count * WC_N + iy) * WC_N;
    for (int p = 0; p < planes_count; ++p) {
        plane_multiplier m = plane_multiplier_of(weights[p]);
        for (int q = 0; q < WC_N / WC_WG; ++q) {
            multiplier_basis basis = multiplier_basis_of(wave_number(lid + q * WC_WG, dk), ky, inv_k[q]);
            line[at[q]] = packed_spectrum(m, &basis, height[q]);
        }
        barrier(CLK_LOCAL_MEM_FENCE);
        inverse_fft(line, twiddle, lid, WC_WG);
        __global cfloat* row = spectrum + (size_t)p * WC_N * WC_N;
        for (int ix = lid; ix < WC_N; ix += WC_WG) row[ix] = (cfloat)(line[ix].re, line[ix].im);
        barrier(CLK_LOCAL_MEM_FENCE);
    }
}

/* WC_COLUMNS adjacent columns per work-group, the column index fastest (dimension 0), so each load of a row
   of the batch is contiguous; plane p's real part to field 2p, its imaginary part to 2p + 1. Global size
   (N, WC_WG, P count). */
__kernel __attribute__((reqd_work_group_size(WC_COLUMNS, WC_WG, 1)))
void inverse_fft_columns(__global const cfloat* spectrum, __constant cascade_grid* grids, const int first,
                         const int planes_count, __global const cfloat* twiddle, __global float* fields) {
    __local cvec lines[WC_COLUMNS][WC_N];
    int c = get_local_id(0), lid = get_local_id(1), ix = get_global_id(0), p = get_global_id(2);
    int reach = grids[first + p / planes_count].reach;
    __local cvec* line = lines[c];
    size_t plane = (size_t)WC_N * WC_N;
    __global const cfloat* column = spectrum + (size_t)p * plane + ix;
    for (int iy = lid; iy < WC_N; iy += WC_WG) {
        cfloat v = wave_index_size(iy) > reach ? (cfloat)(0.0f) : column[iy * WC_N];
        line[bit_reversed(iy)] = cvec_of(v.x, v.y);
    }
    barrier(CLK_LOCAL_MEM_FENCE);
    inverse_fft(line, twiddle, lid, WC_WG);
    __global float* re = fields + (size_t)2 * p * plane + ix;
    for (int iy = lid; iy < WC_N; iy += WC_WG) {
        re[iy * WC_N] = line[iy].re;
        re[plane + iy * WC_N] = line[iy].im;
    }
}
