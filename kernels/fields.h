/* The transformed real fields of one cascade: fields[slot] an N x N float plane in (y, x) order, slot =
   slots[code] (whitecap/fields.py: 2 * plane + 0 for a pair's real part, + 1 for its imaginary part), or
   -1 where the frame did not transform that field. */
#ifndef WHITECAP_FIELDS_H
#define WHITECAP_FIELDS_H
#include "complex.h"

/* Field `code` at row iy, lanes x, x + 1, ..., periodic in x; 0 where absent. */
WC_INLINE real field_at(__global const float* fields, __constant int* slots, int code, int iy, int x) {
    int slot = slots[code];
    if (slot < 0) return 0.0f;
    __global const float* row = fields + ((size_t)slot * WC_N + iy) * WC_N;
#if WC_LANES == 1
    return row[x & (WC_N - 1)];
#else
    if (x >= 0 && x + WC_LANES <= WC_N) return vload_real(0, row + x);
    float lane[WC_LANES];
    for (int l = 0; l < WC_LANES; ++l) lane[l] = row[(x + l) & (WC_N - 1)];
    return vload_real(0, lane);
#endif
}

#endif
