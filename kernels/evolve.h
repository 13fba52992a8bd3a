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

inline multiplier_basis multiplier_basis_at(real kx, real ky) {
    real k2 = kx * kx + ky * ky;
    real inv_k = k2 > 0.0f ? 1.0f / sqrt_real(k2) : 0.0f; /* rsqrt, as PoCL computes it */
    multiplier_basis b = {{1.0f, kx * inv_k, ky * inv_k, kx, ky, -kx * kx * inv_k, -ky * ky * inv_k, -kx * ky * inv_k}};
    return b;
}

/* Two real fields in one complex spectrum, A + iB = (M_A + i M_B) h; weights: (re over the basis,
   im over the basis), built by Packing.weights. Branch-free so that it vectorises. */
inline cvec packed_spectrum(float16 weights, multiplier_basis b, cvec h) {
    real re = weights.s0 * b.term[0] + weights.s1 * b.term[1] + weights.s2 * b.term[2] + weights.s3 * b.term[3]
              + weights.s4 * b.term[4] + weights.s5 * b.term[5] + weights.s6 * b.term[6] + weights.s7 * b.term[7];
    real im = weights.s8 * b.term[0] + weights.s9 * b.term[1] + weights.sa * b.term[2] + weights.sb * b.term[3]
              + weights.sc * b.term[4] + weights.sd * b.term[5] + weights.se * b.term[6] + weights.sf * b.term[7];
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

/* The packed spectrum of weights' field pair at wave vectors (kx, ky). */
inline cvec packed_at(float16 weights, real kx, real ky, cvec h) {
    return packed_spectrum(weights, multiplier_basis_at(kx, ky), h);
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
