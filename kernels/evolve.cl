/* Time evolution of the height spectrum and the spectral multipliers of each real field (MATH.md). */
#include "complex.h"

/* The phase is reduced in double (a float w t loses 3 % RMS height by t = 1e6 s), by the same
   three rounded operations as whitecap.reference.reduced_phase, so both give the same bits. */
#pragma OPENCL FP_CONTRACT OFF
inline double reduced_phase(double omega, double t) {
    double x = omega * t;
    return x - rint(x * 0.15915494309189535) * 6.283185307179586;
}

/* h0 packed per wave vector as float4: (re h0(k), im h0(k), re conj(h0(-k)), im conj(h0(-k))). */
inline cfloat evolved_height(float4 h0, double omega, double t) {
    cfloat rotor = cexp_i((float)reduced_phase(omega, t));
    return cmul((cfloat)(h0.x, h0.y), cconj(rotor)) + cmul((cfloat)(h0.z, h0.w), rotor);
}

/* Every field's spectral multiplier (whitecap/fields.py) is one of these terms, or i times one. */
inline float8 multiplier_basis(float kx, float ky) {
    float k2 = kx * kx + ky * ky;
    float inv_k = k2 > 0.0f ? rsqrt(k2) : 0.0f;
    return (float8)(1.0f, kx * inv_k, ky * inv_k, kx, ky, -kx * kx * inv_k, -ky * ky * inv_k, -kx * ky * inv_k);
}

/* Two real fields in one complex spectrum, A + iB = (M_A + i M_B) h; weights: (re over the basis,
   im over the basis), built by Packing.weights. Branch-free so that it vectorises. */
inline cfloat packed_spectrum(float16 weights, float8 basis, cfloat h) {
    float re = dot(weights.lo.lo, basis.lo) + dot(weights.lo.hi, basis.hi);
    float im = dot(weights.hi.lo, basis.lo) + dot(weights.hi.hi, basis.hi);
    return cmul((cfloat)(re, im), h);
}

inline float wave_number(int index, float dk) { return dk * (float)(index < WC_N / 2 ? index : index - WC_N); }
