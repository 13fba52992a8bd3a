#ifndef WHITECAP_COMPLEX_H
#define WHITECAP_COMPLEX_H

/* Complex numbers as float2: .x real, .y imaginary. */
typedef float2 cfloat;

inline cfloat cmul(cfloat a, cfloat b) { return (cfloat)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

inline cfloat cmul_i(cfloat a) { return (cfloat)(-a.y, a.x); }

inline cfloat cscale(cfloat a, float s) { return a * s; }

/* e^{i phi} for |phi| <= pi (a phase already reduced in double): Cody-Waite reduction to
   |r| <= pi/4 and Taylor polynomials to r^9 and r^10 (truncation < 2e-9). Plain arithmetic, so it
   vectorises where a library sincos does not (PoCL: 50 ns per scalar call). */
inline cfloat cexp_i(float phi) {
    float q = rint(phi * 0.636619772f);
    float r = (phi - q * 1.5707963705062866f) + q * 4.3711388286737929e-8f;
    float r2 = r * r;
    float s = r + r * r2 * (-1.6666667e-1f + r2 * (8.3333333e-3f + r2 * (-1.9841270e-4f + r2 * 2.7557319e-6f)));
    float c = 1.0f + r2 * (-0.5f + r2 * (4.1666667e-2f + r2 * (-1.3888889e-3f + r2 * (2.4801587e-5f + r2 * -2.7557319e-7f))));
    int quadrant = (int)q & 3;
    float cos_phi = quadrant == 0 ? c : quadrant == 1 ? -s : quadrant == 2 ? -c : s;
    float sin_phi = quadrant == 0 ? s : quadrant == 1 ? c : quadrant == 2 ? -s : -c;
    return (cfloat)(cos_phi, sin_phi);
}

inline cfloat cconj(cfloat a) { return (cfloat)(a.x, -a.y); }

#endif
