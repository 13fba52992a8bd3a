/* Time evolution of the height spectrum and the spectral multipliers of each real field (MATH.md §Evolution,
   §Displacement), over WC_LANES adjacent wave vectors at once (complex.h). */
#ifndef WHITECAP_EVOLVE_H
#define WHITECAP_EVOLVE_H
#include "complex.h"

/* The phase is reduced in double (a float w t loses 3 % RMS height by t = 1e6 s) to the same bits as
   whitecap.reference.reduced_phase: x - rint(x / 2 pi) 2 pi. rint is spelt as the 1.5 2^52 rounding
   (exact below 2^52, where every larger double is an integer already), since a library rint does
   not vectorise. */
#pragma OPENCL FP_CONTRACT OFF
inline dreal reduced_phase(dreal omega, double t) {
    dreal x = omega * t;
    dreal turns = x * 0.15915494309189535;
    dreal rounded = fabs_real(turns) < 0x1p52 ? (turns + 0x1.8p52) - 0x1.8p52 : turns;
    return x - rounded * 6.283185307179586;
}
#pragma OPENCL FP_CONTRACT ON

/* h~(k, t) = h0(k) e^{-i w t} + conj(h0(-k)) e^{i w t}; h0m = conj(h0(-k)). */
inline cvec evolved_height(cvec h0, cvec h0m, dreal omega, double t) {
    cvec rotor = cvec_exp_i(convert_real(reduced_phase(omega, t)));
    return cvec_add(cvec_mul(h0, cvec_conj(rotor)), cvec_mul(h0m, rotor));
}

/* Every field's spectral multiplier (whitecap/fields.py) is one of these terms, or i times one. */
typedef struct {
    real term[8];
} multiplier_basis;

/* 1 / |k|, 0 at k = 0 (rsqrt, as PoCL computes it) */
inline real inverse_wavenumber(real kx, real ky) {
    real k2 = kx * kx + ky * ky;
    return k2 > 0.0f ? 1.0f / sqrt_real(k2) : 0.0f;
}

inline multiplier_basis multiplier_basis_of(real kx, real ky, real inv_k) {
    multiplier_basis b = {{1.0f, kx * inv_k, ky * inv_k, kx, ky, -kx * kx * inv_k, -ky * ky * inv_k, -kx * ky * inv_k}};
    return b;
}

inline multiplier_basis multiplier_basis_at(real kx, real ky) {
    return multiplier_basis_of(kx, ky, inverse_wavenumber(kx, ky));
}

/* Two real fields in one complex spectrum, A + iB = (M_A + i M_B) h, with M_A + i M_B's real part the weight
   re_weight times basis term re_term and its imaginary part im_weight times term im_term (weight 0 where it has
   none): Packing.weights, (re over the basis, im over the basis), has at most one non-zero weight in each. */
typedef struct {
    int re_term, im_term;
    float re_weight, im_weight;
} plane_multiplier;

inline plane_multiplier plane_multiplier_of(float16 weights) {
    float w[16];
    vstore16(weights, 0, w);
    plane_multiplier m = {0, 0, 0.0f, 0.0f};
    for (int j = 0; j < 8; ++j) {
        if (w[j] != 0.0f) m.re_term = j, m.re_weight = w[j];
        if (w[8 + j] != 0.0f) m.im_term = j, m.im_weight = w[8 + j];
    }
    return m;
}

/* The weighted sums over the whole basis, the same bits: every other product is a zero, and + 0 makes a
   zero's sign theirs (a sum with +0 in it). */
inline cvec packed_spectrum(plane_multiplier m, const multiplier_basis* b, cvec h) {
    real re = m.re_weight * b->term[m.re_term] + 0.0f, im = m.im_weight * b->term[m.im_term] + 0.0f;
    return cvec_mul(cvec_of(re, im), h);
}

inline float wave_number(int index, float dk) { return dk * (float)(index < WC_N / 2 ? index : index - WC_N); }

/* h~(k, t) of lane group i: h0 holds (re h0(k), im h0(k), re conj(h0(-k)), im conj(h0(-k))) as four
   runs of WC_LANES per group, omega one run (whitecap.opencl's lane_blocks, or (ky, kx) order for one lane). */
inline cvec evolved_height_at(__global const float* h0, __global const double* omega, size_t i, double t) {
    __global const float* h = h0 + 4 * WC_LANES * i;
    return evolved_height(cvec_of(vload_real(0, h), vload_real(1, h)), cvec_of(vload_real(2, h), vload_real(3, h)),
                          vload_dreal(i, omega), t);
}

/* Per cascade: the wave-number step 2 pi / patch, the grid spacing, patch_0 / patch_c (cascade 0's grid in
   this cascade's texels, for the summed foam strain), and the reach: the largest |wave index| along either
   axis of a wave vector with energy (beyond it h0 is zero, and so are whole lines of the transforms). */
typedef struct {
    float dk, spacing;
    double ratio;
    int reach;
} cascade_grid;

/* |m| of the wave index m = index or index - N. */
inline int wave_index_size(int index) { return index < WC_N / 2 ? index : WC_N - index; }

#endif
