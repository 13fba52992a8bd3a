/* Inverse FFT of the packed spectra for CPUs: WC_LANES adjacent lines per work-item, one per vector
   lane, so every butterfly is a plain vector operation over lines and every load a whole cache line.
   Pass 1 evolves h~(k, t) and transforms along ky; pass 2 along kx. Each pass reads its lines
   contiguously across lanes and writes them transposed, so the result is in natural (y, x) order.
   Everything a work-item reads lies in one contiguous block ("lane-group blocks": [group][line
   position][lane]), which keeps its pages few: reading a column strip of rows N apart would touch
   a page per row and miss the TLB at N >= 1024.
   Compile-time: WC_N (a power of two, >= 2 WC_LANES), WC_LOG2N, WC_LANES (8). */
#include "complex.h"

#if WC_LANES != 8
#error "fft_lanes.cl is written for 8 lanes (float8 lines, 8 x 8 transposes)"
#endif

inline int bit_reversed(int i) {
    int r = 0;
    for (int b = 0; b < WC_LOG2N; ++b, i >>= 1) r = (r << 1) | (i & 1);
    return r;
}

/* Unnormalised inverse DFT in place of lines loaded in bit-reversed order: radix-2 decimation in
   time, two stages at a time (spans s and 2s) from span 1, or 2 after a first radix-2 stage when
   log2 N is odd. twiddle[j] = e^{2 pi i j / N}. */
inline void inverse_fft_lanes(__local cvec* x, __global const cfloat* twiddle) {
    int span = 1;
    if (WC_LOG2N & 1) {
        for (int b = 0; b < WC_N; b += 2) {
            cvec a0 = x[b], a1 = x[b + 1];
            x[b] = cvec_add(a0, a1);
            x[b + 1] = cvec_sub(a0, a1);
        }
        span = 2;
    }
    for (; span < WC_N; span *= 4) {
        int stride1 = WC_N / (2 * span), stride2 = WC_N / (4 * span);
        for (int block = 0; block < WC_N; block += 4 * span)
            for (int k = 0; k < span; ++k) {
                cfloat w1 = twiddle[k * stride1], w2 = twiddle[k * stride2]; /* e^{i pi k / s}, e^{i pi k / 2s} */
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
    }
}

/* 8 x 8 transposes in registers, so that a work-item writes whole 64-byte lines: lane l of
   v[0] ... v[7] is element l of the line. */
#define WC_EACH_LANE(M) M(0) M(1) M(2) M(3) M(4) M(5) M(6) M(7)
#define WC_ACROSS(v, l) ((v)[0].s##l, (v)[1].s##l, (v)[2].s##l, (v)[3].s##l, (v)[4].s##l, (v)[5].s##l, (v)[6].s##l, \
                         (v)[7].s##l)
#define WC_INTERLEAVE (uint16)(0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15)

/* Lane l of x[j] to element (first + l, j) of an N x N plane: in natural order, out[(first + l) N + j],
   or in lane-group blocks, out[((j / L) N + first + l) L + j % L], so that lanes of the next pass
   (consecutive j) are consecutive. Either way lane l of x[j0 ... j0 + 7] is 8 consecutive complex
   numbers, one line. */
inline void store_transposed(__local const cvec* x, __global cfloat* out, int first, int blocks) {
    size_t stride = blocks ? WC_LANES : WC_N;
    for (int j0 = 0; j0 < WC_N; j0 += WC_LANES) {
        ulong8 z[WC_LANES]; /* (re, im) of the lanes of x[j0 + i], each pair as 64 bits */
        for (int i = 0; i < WC_LANES; ++i) z[i] = as_ulong8(shuffle2(x[j0 + i].re, x[j0 + i].im, WC_INTERLEAVE));
        __global ulong* to = (__global ulong*)(out + (blocks ? (size_t)(j0 / WC_LANES) * WC_N * WC_LANES : j0)
                                               + first * stride);
#define WC_STORE_LANE(l) vstore8((ulong8)WC_ACROSS(z, l), 0, to + (l) * stride);
        WC_EACH_LANE(WC_STORE_LANE)
#undef WC_STORE_LANE
    }
}

/* Global size N / WC_LANES: lanes are the columns x0 + l. In lane-group blocks (g = x0 / L):
   h0[((g N + ky) 4 + c) L + l] for c = (re h0(k), im h0(k), re conj(h0(-k)), im conj(h0(-k))),
   omega[(g N + ky) L + l]; transposed: (P, N, N), plane p in lane-group blocks of y.
   Bit p of hermitian: plane p holds one real field, so its spectrum is Hermitian and its column
   transforms obey G(-kx, y) = conj(G(kx, y)): only columns kx <= N / 2 are made, pass 2 mirrors. */
__kernel __attribute__((reqd_work_group_size(1, 1, 1)))
void inverse_fft_columns_evolved_lanes(__global const float* h0, __global const double* omega, const double t,
                                       const float dk, const int planes_count, const int hermitian,
                                       __constant float16* weights, __global const cfloat* twiddle,
                                       __global cfloat* transposed) {
    __local cvec height[WC_N], line[WC_N];
    int x0 = get_global_id(0) * WC_LANES;
    int wanted = x0 <= WC_N / 2 ? (1 << planes_count) - 1 : ((1 << planes_count) - 1) & ~hermitian;
    if (!wanted) return;
    float lane[WC_LANES];
    for (int l = 0; l < WC_LANES; ++l) lane[l] = wave_number(x0 + l, dk);
    real kx = vload_real(0, lane);
    size_t block = (size_t)x0 * WC_N;
    for (int iy = 0; iy < WC_N; ++iy) {
        __global const float* h = h0 + (block + iy * WC_LANES) * 4;
        height[iy] = evolved_height(cvec_of(vload_real(0, h), vload_real(1, h)),
                                    cvec_of(vload_real(2, h), vload_real(3, h)),
                                    vload_dreal(0, omega + block + iy * WC_LANES), t);
    }
    for (int p = 0; p < planes_count; ++p) {
        if (!((wanted >> p) & 1)) continue;
        float16 w = weights[p];
        for (int iy = 0; iy < WC_N; ++iy)
            line[bit_reversed(iy)] = packed_spectrum(w, multiplier_basis_at(kx, wave_number(iy, dk)), height[iy]);
        inverse_fft_lanes(line, twiddle);
        store_transposed(line, transposed + (size_t)p * WC_N * WC_N, x0, 1);
    }
}

/* Rows y0 ... y0 + L - 1 of a plane from the column pass's lane-group block, transformed along kx. */
inline void transformed_rows(__local cvec* line, __global const cfloat* block, __global const cfloat* twiddle) {
    for (int kx = 0; kx < WC_N; ++kx) line[bit_reversed(kx)] = load_lanes(block + kx * WC_LANES);
    inverse_fft_lanes(line, twiddle);
}

/* Rows y0 ... y0 + 2L - 1 of a Hermitian plane (two lane-group blocks, a then b), two rows per lane:
   each row's transform is real, so Z = G_a + i G_b transforms to (row a) + i (row b), one line for
   two. Its columns kx > N / 2 are conj(G(N - kx)). */
inline void transformed_row_pairs(__local cvec* line, __global const cfloat* block, __global const cfloat* twiddle) {
    __global const cfloat* next = block + WC_N * WC_LANES;
    for (int kx = 0; kx < WC_N; ++kx) {
        int mirrored = kx > WC_N / 2, from = (mirrored ? WC_N - kx : kx) * WC_LANES;
        cvec a = load_lanes(block + from), b = load_lanes(next + from);
        real sign = mirrored ? -1.0f : 1.0f;
        line[bit_reversed(kx)] = cvec_of(a.re - sign * b.im, sign * a.im + b.re);
    }
    inverse_fft_lanes(line, twiddle);
}

/* The transformed row pairs to rows y0 + l (real parts), then to rows y0 + L + l (imaginary parts),
   L rows at a time (2L rows a power of two apart would compete for the same cache sets): into a
   plane as (v, 0), or as a real field, float32, or float16 rounded to nearest even when as_half. */
inline void store_row_pairs(__local const cvec* x, __global void* out, int y0, int complex_plane, int as_half) {
    for (int part = 0; part < 2; ++part)
        for (int j0 = 0; j0 < WC_N; j0 += WC_LANES) {
            float8 v[WC_LANES];
            for (int i = 0; i < WC_LANES; ++i) v[i] = part ? x[j0 + i].im : x[j0 + i].re;
            size_t at = (size_t)(y0 + part * WC_LANES) * WC_N + j0; /* element (row, j0) of lane 0 */
#define WC_STORE_LANE(l)                                                                                 \
    {                                                                                                    \
        float8 row = (float8)WC_ACROSS(v, l);                                                            \
        size_t i = at + (l) * WC_N;                                                                      \
        if (complex_plane)                                                                               \
            vstore16(shuffle2(row, (float8)(0.0f), WC_INTERLEAVE), 0, (__global float*)out + 2 * i);     \
        else if (as_half)                                                                                \
            vstore_half8_rte(row, 0, (__global half*)out + i);                                           \
        else                                                                                             \
            vstore8(row, 0, (__global float*)out + i);                                                   \
    }
            WC_EACH_LANE(WC_STORE_LANE)
#undef WC_STORE_LANE
        }
}

/* Global size (N / WC_LANES, P): lanes are the rows y0 + l, written to planes in natural order. A
   Hermitian plane takes two blocks of rows per work-item, so half of its work-items have none. */
__kernel __attribute__((reqd_work_group_size(1, 1, 1)))
void inverse_fft_rows_lanes(__global const cfloat* transposed, const int hermitian, __global const cfloat* twiddle,
                            __global cfloat* planes) {
    __local cvec line[WC_N];
    int g = get_global_id(0), p = get_global_id(1);
    size_t plane = (size_t)p * WC_N * WC_N;
    if ((hermitian >> p) & 1) {
        int y0 = 2 * g * WC_LANES;
        if (y0 >= WC_N) return;
        transformed_row_pairs(line, transposed + plane + (size_t)y0 * WC_N, twiddle);
        store_row_pairs(line, planes + plane, y0, 1, 0);
    } else {
        int y0 = g * WC_LANES;
        transformed_rows(line, transposed + plane + (size_t)y0 * WC_N, twiddle);
        store_transposed(line, planes + plane, y0, 0);
    }
}

/* A height-only frame's last pass: plane 0 holds h alone (Hermitian), transformed exactly as in
   inverse_fft_rows_lanes and written straight to the (N, N) height output. Global size N / 2L. */
__kernel __attribute__((reqd_work_group_size(1, 1, 1)))
void inverse_fft_rows_to_height_lanes(__global const cfloat* transposed, __global const cfloat* twiddle,
                                      __global float* height, const int as_half) {
    __local cvec line[WC_N];
    int y0 = 2 * get_global_id(0) * WC_LANES;
    transformed_row_pairs(line, transposed + (size_t)y0 * WC_N, twiddle);
    store_row_pairs(line, height, y0, 0, as_half);
}
