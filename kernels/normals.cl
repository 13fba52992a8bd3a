/* Tangents, normals and the Jacobian of the displaced surface (x + chop Dx, y + chop Dy, h), MATH.md:
   spectrally from the derivative fields, or by central periodic differences of the displaced grid. */
#include "complex.h"

/* slots[code] = 2 * plane + (0 real | 1 imaginary) of that field in planes, or -1 when absent. */
inline float field_at(__global const cfloat* planes, __constant int* slots, int code, int i) {
    int slot = slots[code];
    if (slot < 0) return 0.0f;
    cfloat v = planes[(size_t)(slot >> 1) * WC_N * WC_N + i];
    return (slot & 1) ? v.y : v.x;
}

typedef struct {
    float3 tx, ty; /* d/dx and d/dy of the displaced position */
} tangents;

inline tangents spectral_tangents(__global const cfloat* planes, __constant int* slots, int i, float chop) {
    float dxx = chop * field_at(planes, slots, 5, i), dyy = chop * field_at(planes, slots, 6, i);
    float dxy = chop * field_at(planes, slots, 7, i);
    tangents t = {(float3)(1.0f + dxx, dxy, field_at(planes, slots, 3, i)),
                  (float3)(dxy, 1.0f + dyy, field_at(planes, slots, 4, i))};
    return t;
}

inline float3 displaced_difference(__global const cfloat* planes, __constant int* slots, int ahead, int behind,
                                   float chop) {
    return (float3)(chop * (field_at(planes, slots, 1, ahead) - field_at(planes, slots, 1, behind)),
                    chop * (field_at(planes, slots, 2, ahead) - field_at(planes, slots, 2, behind)),
                    field_at(planes, slots, 0, ahead) - field_at(planes, slots, 0, behind));
}

inline tangents difference_tangents(__global const cfloat* planes, __constant int* slots, int ix, int iy,
                                    float chop, float spacing) {
    int row = iy * WC_N, mask = WC_N - 1;
    float step = 2.0f * spacing;
    float3 dx = displaced_difference(planes, slots, row + ((ix + 1) & mask), row + ((ix - 1) & mask), chop);
    float3 dy = displaced_difference(planes, slots, ((iy + 1) & mask) * WC_N + ix, ((iy - 1) & mask) * WC_N + ix,
                                     chop);
    tangents t = {(float3)(step + dx.x, dx.y, dx.z) / step, (float3)(dy.x, step + dy.y, dy.z) / step};
    return t;
}

inline tangents surface_tangents(__global const cfloat* planes, __constant int* slots, int ix, int iy, float chop,
                                 float spacing, int spectral) {
    if (spectral) return spectral_tangents(planes, slots, iy * WC_N + ix, chop);
    return difference_tangents(planes, slots, ix, iy, chop, spacing);
}

/* J = (1 + chop dDx/dx)(1 + chop dDy/dy) - chop^2 (dDx/dy)(dDy/dx) = z of tx x ty. */
inline float jacobian_of(tangents t) { return t.tx.x * t.ty.y - t.tx.y * t.ty.x; }
