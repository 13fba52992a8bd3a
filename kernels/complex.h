#ifndef WHITECAP_COMPLEX_H
#define WHITECAP_COMPLEX_H

/* Complex numbers as float2: .x real, .y imaginary. */
typedef float2 cfloat;

inline cfloat cmul(cfloat a, cfloat b) { return (cfloat)(a.x * b.x - a.y * b.y, a.x * b.y + a.y * b.x); }

inline cfloat cmul_i(cfloat a) { return (cfloat)(-a.y, a.x); }

inline cfloat cscale(cfloat a, float s) { return a * s; }

/* e^{i phi} */
inline cfloat cexp_i(float phi) {
    float c;
    float s = sincos(phi, &c);
    return (cfloat)(c, s);
}

inline cfloat cconj(cfloat a) { return (cfloat)(a.x, -a.y); }

#endif
