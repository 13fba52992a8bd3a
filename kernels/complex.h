#ifndef WHITECAP_COMPLEX_H
#define WHITECAP_COMPLEX_H

/* Stored complex numbers: float2, .x real, .y imaginary. */
typedef float2 cfloat;

inline cfloat cmul(cfloat a, cfloat b) { return (cfloat)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

inline cfloat cmul_i(cfloat a) { return (cfloat)(-a.y, a.x); }

#include "lanes.h"

/* Complex numbers over WC_LANES (8) vector lanes (one line or wave vector per lane; WC_LANES 1: scalar),
   real and imaginary parts apart, so that every operation is a plain vector operation. */
typedef struct {
    real re, im;
} cvec;

inline cvec cvec_of(real re, real im) {
    cvec z = {re, im};
    return z;
}

inline cvec cvec_add(cvec a, cvec b) { return cvec_of(a.re + b.re, a.im + b.im); }

inline cvec cvec_sub(cvec a, cvec b) { return cvec_of(a.re - b.re, a.im - b.im); }

inline cvec cvec_mul(cvec a, cvec b) { return cvec_of(a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re); }

/* Every lane times one stored complex number (a twiddle). */
inline cvec cvec_scale(cvec a, cfloat w) { return cvec_of(a.re * w.x - a.im * w.y, a.re * w.y + a.im * w.x); }

inline cvec cvec_mul_i(cvec a) { return cvec_of(-a.im, a.re); }

inline cvec cvec_conj(cvec a) { return cvec_of(a.re, -a.im); }

/* e^{i phi} for |phi| <= pi (a phase already reduced in double): folded into |r| <= pi/2 by
   sin(pi - phi) = sin(phi), cos(pi - phi) = -cos(phi), then Taylor polynomials to r^13 and r^14
   (truncation < 7e-10). Plain arithmetic and selects, so it vectorises where a library sincos does not. */
inline cvec cvec_exp_i(real phi) {
    real r = fabs_real(phi) > 1.5707963267948966f
                 ? (copysign_real(3.1415927410125732f, phi) - phi) - copysign_real(8.742278e-8f, phi)
                 : phi;
    real r2 = r * r;
    real s = r * (1.0f + r2 * (-1.6666667e-1f + r2 * (8.3333333e-3f + r2 * (-1.9841270e-4f + r2 * (2.7557319e-6f
             + r2 * (-2.5052108e-8f + r2 * 1.6059044e-10f))))));
    real c = 1.0f + r2 * (-0.5f + r2 * (4.1666667e-2f + r2 * (-1.3888889e-3f + r2 * (2.4801587e-5f
             + r2 * (-2.7557319e-7f + r2 * (2.0876757e-9f + r2 * -1.1470746e-11f))))));
    return cvec_of(fabs_real(phi) > 1.5707963267948966f ? -c : c, s);
}

/* WC_LANES consecutive stored complex numbers as one cvec. */
#if WC_LANES == 8
inline cvec load_lanes(__global const cfloat* from) {
    __global const float* f = (__global const float*)from;
    float16 a = wc_load16(0, f);
    return cvec_of(a.even, a.odd);
}
#endif

#endif
