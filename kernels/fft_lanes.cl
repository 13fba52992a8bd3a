/* Inverse FFT of the packed spectra for CPUs: WC_LANES adjacent lines per work-item, one per vector
   lane, so every butterfly (fft.h) is a plain vector operation over lines and every load a whole cache line.
   Pass 1 evolves h~(k, t) and transforms along ky; pass 2 along kx. Each pass reads its lines
   contiguously across lanes and writes them transposed, so the result is in natural (y, x) order.
   Everything a work-item reads lies in one contiguous block ("lane-group blocks": [group][line
   position][lane]), which keeps its pages few: reading a column strip of rows N apart would touch
   a page per row and miss the TLB at N >= 1024. Every pass runs over cascades first ... first + count - 1
   (the last global dimension), each with its own h0, omega, spectrum and fields, one after another.
   Compile-time: WC_N (a power of two, >= 2 WC_LANES), WC_LOG2N, WC_LANES (8), WC_PLANES (the most planes). */
#include "evolve.h"
#include "fft.h"

#if WC_LANES != 8
#error "fft_lanes.cl is written for 8 lanes (float8 lines, 8 x 8 transposes)"
#endif

/* 8 x 8 transposes in registers, so that a work-item writes whole 64-byte lines: lane l of
   v[0] ... v[7] is element l of the line. */
#define WC_EACH_LANE(M) M(0) M(1) M(2) M(3) M(4) M(5) M(6) M(7)
#define WC_ACROSS(v, l) ((v)[0].s##l, (v)[1].s##l, (v)[2].s##l, (v)[3].s##l, (v)[4].s##l, (v)[5].s##l, (v)[6].s##l, \
                         (v)[7].s##l)

/* Lane l of x[j] to element (first + l, j) of an N x N complex plane in lane-group blocks,
   out[((j / L) N + first + l) L + j % L], so that lanes of the next pass (consecutive j) are consecutive:
   lane l of x[j0 ... j0 + 7] is 8 consecutive complex numbers, one line. */
inline void store_transposed(__local const cvec* x, __global cfloat* out, int first) {
    for (int j0 = 0; j0 < WC_N; j0 += WC_LANES) {
        ulong8 z[WC_LANES]; /* (re, im) of the lanes of x[j0 + i], each pair as 64 bits */
        for (int i = 0; i < WC_LANES; ++i) z[i] = as_ulong8(wc_interleave(x[j0 + i].re, x[j0 + i].im));
        __global ulong* to = (__global ulong*)(out + ((size_t)(j0 / WC_LANES) * WC_N + first) * WC_LANES);
#define WC_STORE_LANE(l) wc_stream8((ulong8)WC_ACROSS(z, l), 0, to + (l) * WC_LANES);
        WC_EACH_LANE(WC_STORE_LANE)
#undef WC_STORE_LANE
    }
}

/* Lane l of x[j].re to out[re_at + l N + j], then of x[j].im to out[im_at + l N + j] (L rows at a time: 2L
   rows a power of two apart would compete for the same cache sets), in elements of float32, or of float16
   rounded to nearest even when as_half. */
inline void store_rows(__local const cvec* x, __global float* out, size_t re_at, size_t im_at, int as_half) {
    for (int part = 0; part < 2; ++part)
        for (int j0 = 0; j0 < WC_N; j0 += WC_LANES) {
            float8 v[WC_LANES];
            for (int i = 0; i < WC_LANES; ++i) v[i] = part ? x[j0 + i].im : x[j0 + i].re;
            size_t at = (part ? im_at : re_at) + j0; /* element (row, j0) of lane 0 */
#define WC_STORE_LANE(l)                                                                                 \
    {                                                                                                    \
        float8 row = (float8)WC_ACROSS(v, l);                                                            \
        size_t i = at + (l) * WC_N;                                                                      \
        if (as_half)                                                                                     \
            wc_store_half8_rte(row, 0, (__global half*)out + i);                                         \
        else                                                                                             \
            wc_store8(row, 0, out + i);                                                                  \
    }
            WC_EACH_LANE(WC_STORE_LANE)
#undef WC_STORE_LANE
        }
}

/* Whether every column x0 ... x0 + L - 1 of a lane group lies beyond a cascade's reach (|m| > reach for each):
   pass 1 skips those columns and pass 2 takes them as zero. */
inline int beyond_reach(int x0, int reach) { return x0 > reach && x0 + WC_LANES - 1 < WC_N - reach; }

/* Work-item g of n takes lane group interleaved(g, n): the even ones the first half, the odd ones the second, so
   that each half of the work-items (PoCL's threads take runs of consecutive ones) has its share of the costly
   groups (two planes at kx <= N / 2, none beyond a coarse cascade's reach) and of the cheap ones. */
inline int interleaved(int g, int n) { return (g & 1) ? (n + 1) / 2 + g / 2 : g / 2; }

/* Global size (N / WC_LANES, count): lanes are the columns x0 + l. In lane-group blocks (g = x0 / L):
   h0 and omega as evolve.h reads them at group g N + ky; spectrum: (P, N, N), plane p in lane-group blocks of y.
   Bit p of hermitian: plane p holds one real field, so its spectrum is Hermitian and its column
   transforms obey G(-kx, y) = conj(G(kx, y)): only columns kx <= N / 2 are made, pass 2 mirrors. */
__kernel __attribute__((reqd_work_group_size(1, 1, 1)))
void inverse_fft_columns_evolved_lanes(__global const float* h0, __global const double* omega, const double t,
                                       __constant cascade_grid* grids, const int first, const int planes_count,
                                       __constant float16* weights, __global const cfloat* twiddle,
                                       __global cfloat* spectrum, const int hermitian) {
    __local cvec lines[WC_PLANES][WC_N];
    int x0 = interleaved(get_global_id(0), get_global_size(0)) * WC_LANES, c = get_global_id(1);
    int wanted = x0 <= WC_N / 2 ? (1 << planes_count) - 1 : ((1 << planes_count) - 1) & ~hermitian;
    int reach = grids[first + c].reach;
    if (!wanted || beyond_reach(x0, reach)) return; /* pass 2 takes them as zero */
    size_t cascade = (size_t)(first + c) * WC_N * WC_N, group = cascade / WC_LANES + (size_t)x0 * WC_N / WC_LANES;
    float dk = grids[first + c].dk, lane[WC_LANES];
    for (int l = 0; l < WC_LANES; ++l) lane[l] = wave_number(x0 + l, dk);
    real kx = vload_real(0, lane);
    plane_multiplier multipliers[WC_PLANES];
    for (int p = 0; p < planes_count; ++p) multipliers[p] = plane_multiplier_of(weights[p]);
    for (int iy = 0; iy < WC_N; ++iy) {
        cvec h = evolved_height_at(h0, omega, group + iy, t);
        multiplier_basis basis = multiplier_basis_at(kx, wave_number(iy, dk));
        int at = bit_reversed(iy);
        for (int p = 0; p < planes_count; ++p)
            if ((wanted >> p) & 1) lines[p][at] = packed_spectrum(multipliers[p], &basis, h);
    }
    spectrum += (size_t)c * planes_count * WC_N * WC_N;
    for (int p = 0; p < planes_count; ++p) {
        if (!((wanted >> p) & 1)) continue;
        inverse_fft(lines[p], twiddle, 0, 1);
        store_transposed(lines[p], spectrum + (size_t)p * WC_N * WC_N, x0);
    }
}

/* Column kx of the column pass's lane-group block: zero where the whole lane group of columns lies beyond the
   reach (the column pass skipped it). */
inline cvec column_at(__global const cfloat* block, int kx, int reach) {
    return beyond_reach(kx & ~(WC_LANES - 1), reach) ? cvec_of(0.0f, 0.0f) : load_lanes(block + kx * WC_LANES);
}

/* Rows y0 ... y0 + L - 1 of a plane from the column pass's lane-group block, transformed along kx. */
inline void transformed_rows(__local cvec* line, __global const cfloat* block, __global const cfloat* twiddle,
                             int reach) {
    for (int kx = 0; kx < WC_N; ++kx) line[bit_reversed(kx)] = column_at(block, kx, reach);
    inverse_fft(line, twiddle, 0, 1);
}

/* Rows y0 ... y0 + 2L - 1 of a Hermitian plane (two lane-group blocks, a then b), two rows per lane:
   each row's transform is real, so Z = G_a + i G_b transforms to (row a) + i (row b), one line for
   two. Its columns kx > N / 2 are conj(G(N - kx)). */
inline void transformed_row_pairs(__local cvec* line, __global const cfloat* block, __global const cfloat* twiddle,
                                  int reach) {
    __global const cfloat* next = block + WC_N * WC_LANES;
    for (int kx = 0; kx < WC_N; ++kx) {
        int mirrored = kx > WC_N / 2, from = mirrored ? WC_N - kx : kx;
        cvec a = column_at(block, from, reach), b = column_at(next, from, reach);
        real sign = mirrored ? -1.0f : 1.0f;
        line[bit_reversed(kx)] = cvec_of(a.re - sign * b.im, sign * a.im + b.re);
    }
    inverse_fft(line, twiddle, 0, 1);
}

/* Global size (N / WC_LANES, P, count): lanes are the rows y0 + l, written to fields (fields.h): plane p's
   real part to field 2p, its imaginary part to 2p + 1. A Hermitian plane takes two blocks of rows per
   work-item, so half of its work-items have none. */
__kernel __attribute__((reqd_work_group_size(1, 1, 1)))
void inverse_fft_rows_lanes(__global const cfloat* spectrum, __constant cascade_grid* grids, const int first,
                            const int hermitian, __global const cfloat* twiddle, __global float* fields) {
    __local cvec line[WC_N];
    int g = get_global_id(0), p = get_global_id(1), planes = get_global_size(1), c = get_global_id(2);
    size_t plane = (size_t)WC_N * WC_N, field = (size_t)(c * planes + p) * 2 * plane;
    int reach = grids[first + c].reach;
    spectrum += (size_t)(c * planes + p) * plane;
    if ((hermitian >> p) & 1) {
        int y0 = 2 * g * WC_LANES;
        if (y0 >= WC_N) return;
        transformed_row_pairs(line, spectrum + (size_t)y0 * WC_N, twiddle, reach);
        store_rows(line, fields, field + (size_t)y0 * WC_N, field + (size_t)(y0 + WC_LANES) * WC_N, 0);
    } else {
        int y0 = g * WC_LANES;
        transformed_rows(line, spectrum + (size_t)y0 * WC_N, twiddle, reach);
        store_rows(line, fields, field + (size_t)y0 * WC_N, field + plane + (size_t)y0 * WC_N, 0);
    }
}

/* A height-only frame's last pass: plane 0 holds h alone (Hermitian), transformed exactly as in
   inverse_fft_rows_lanes and written straight to the (count, N, N) height output. Global size (N / 2L, count). */
__kernel __attribute__((reqd_work_group_size(1, 1, 1)))
void inverse_fft_rows_to_height_lanes(__global const cfloat* spectrum, __constant cascade_grid* grids,
                                      const int first, __global const cfloat* twiddle, __global float* height,
                                      const int as_half) {
    __local cvec line[WC_N];
    int y0 = 2 * get_global_id(0) * WC_LANES, c = get_global_id(1);
    size_t plane = (size_t)c * WC_N * WC_N;
    transformed_row_pairs(line, spectrum + plane + (size_t)y0 * WC_N, twiddle, grids[first + c].reach);
    store_rows(line, height, plane + (size_t)y0 * WC_N, plane + (size_t)(y0 + WC_LANES) * WC_N, as_half);
}
