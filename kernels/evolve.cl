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

/* Field codes as in whitecap/fields.py: h, Dx, Dy, dh/dx, dh/dy, dDx/dx, dDy/dy, dDx/dy. */
inline cfloat spectral_multiplier(int field, float kx, float ky) {
    float k = hypot(kx, ky);
    float inv_k = k > 0.0f ? 1.0f / k : 0.0f;
    switch (field) {
        case 0: return (cfloat)(1.0f, 0.0f);
        case 1: return (cfloat)(0.0f, kx * inv_k);
        case 2: return (cfloat)(0.0f, ky * inv_k);
        case 3: return (cfloat)(0.0f, kx);
        case 4: return (cfloat)(0.0f, ky);
        case 5: return (cfloat)(-kx * kx * inv_k, 0.0f);
        case 6: return (cfloat)(-ky * ky * inv_k, 0.0f);
        case 7: return (cfloat)(-kx * ky * inv_k, 0.0f);
        default: return (cfloat)(0.0f, 0.0f);
    }
}

/* Two real fields in one complex spectrum, A + iB. */
inline cfloat packed_spectrum(int2 codes, cfloat h, float kx, float ky) {
    return cmul(spectral_multiplier(codes.x, kx, ky), h) + cmul_i(cmul(spectral_multiplier(codes.y, kx, ky), h));
}

inline float wave_number(int index, float dk) { return dk * (float)(index < WC_N / 2 ? index : index - WC_N); }
