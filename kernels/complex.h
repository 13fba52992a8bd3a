#ifndef WHITECAP_COMPLEX_H
#define WHITECAP_COMPLEX_H

/* Complex numbers as float2: .x real, .y imaginary. */
typedef float2 cfloat;

inline cfloat cmul(cfloat a, cfloat b) { return (cfloat)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

inline cfloat cmul_i(cfloat a) { return (cfloat)(-a.y, a.x); }

/* e^{i phi} for |phi| <= pi (a phase already reduced in double): folded into |r| <= pi/2 by
   sin(pi - phi) = sin(phi), cos(pi - phi) = -cos(phi), then Taylor polynomials to r^13 and r^14
   (truncation < 7e-10). Plain arithmetic, so it vectorises where a library sincos does not. */
inline cfloat cexp_i(float phi) {
    int fold = fabs(phi) > 1.5707963267948966f;
    float r = fold ? (copysign(3.1415927410125732f, phi) - phi) - copysign(8.742278e-8f, phi) : phi;
    float r2 = r * r;
    float s = r * (1.0f + r2 * (-1.6666667e-1f + r2 * (8.3333333e-3f + r2 * (-1.9841270e-4f + r2 * (2.7557319e-6f
              + r2 * (-2.5052108e-8f + r2 * 1.6059044e-10f))))));
    float c = 1.0f + r2 * (-0.5f + r2 * (4.1666667e-2f + r2 * (-1.3888889e-3f + r2 * (2.4801587e-5f
              + r2 * (-2.7557319e-7f + r2 * (2.0876757e-9f + r2 * -1.1470746e-11f))))));
    return (cfloat)(fold ? -c : c, s);
}

inline cfloat cconj(cfloat a) { return (cfloat)(a.x, -a.y); }

#endif
