/* Tangents, normals and the Jacobian of the displaced surface (x + chop Dx, y + chop Dy, h), MATH.md §Normals:
   spectrally from the derivative fields, or by central periodic differences of the displaced grid.
   Each work-item takes WC_LANES consecutive x of one row (complex.h). */
#include "complex.h"

/* slots[code] = 2 * plane + (0 real | 1 imaginary) of that field in planes, or -1 when absent.
   Lanes: x, x + 1, ..., periodic in x. */
inline real field_at(__global const cfloat* planes, __constant int* slots, int code, int iy, int x) {
    int slot = slots[code];
    if (slot < 0) return 0.0f;
    __global const float* row = (__global const float*)(planes + ((size_t)(slot >> 1) * WC_N + iy) * WC_N);
    int part = slot & 1;
#if WC_LANES == 1
    return row[2 * (x & (WC_N - 1)) + part];
#else
    if (x >= 0 && x + WC_LANES <= WC_N) {
        cvec v = load_lanes((__global const cfloat*)row + x);
        return part ? v.im : v.re;
    }
    float lane[WC_LANES];
    for (int l = 0; l < WC_LANES; ++l) lane[l] = row[2 * ((x + l) & (WC_N - 1)) + part];
    return vload_real(0, lane);
#endif
}

typedef struct {
    real x, y, z;
} vec3;

inline vec3 vec3_of(real x, real y, real z) {
    vec3 v = {x, y, z};
    return v;
}

typedef struct {
    vec3 tx, ty; /* d/dx and d/dy of the displaced position */
} tangents;

inline tangents spectral_tangents(__global const cfloat* planes, __constant int* slots, int iy, int x, float chop) {
    real dxx = chop * field_at(planes, slots, 5, iy, x), dyy = chop * field_at(planes, slots, 6, iy, x);
    real dxy = chop * field_at(planes, slots, 7, iy, x);
    tangents t = {vec3_of(1.0f + dxx, dxy, field_at(planes, slots, 3, iy, x)),
                  vec3_of(dxy, 1.0f + dyy, field_at(planes, slots, 4, iy, x))};
    return t;
}

/* The displaced position at (ahead) minus at (behind), over rows and first x. */
inline vec3 displaced_difference(__global const cfloat* planes, __constant int* slots, int row_ahead, int x_ahead,
                                 int row_behind, int x_behind, float chop) {
    real dx = field_at(planes, slots, 1, row_ahead, x_ahead) - field_at(planes, slots, 1, row_behind, x_behind);
    real dy = field_at(planes, slots, 2, row_ahead, x_ahead) - field_at(planes, slots, 2, row_behind, x_behind);
    real dh = field_at(planes, slots, 0, row_ahead, x_ahead) - field_at(planes, slots, 0, row_behind, x_behind);
    return vec3_of(chop * dx, chop * dy, dh);
}

inline tangents difference_tangents(__global const cfloat* planes, __constant int* slots, int iy, int x, float chop,
                                    float spacing) {
    int mask = WC_N - 1;
    float scale = 0.5f / spacing;
    vec3 dx = displaced_difference(planes, slots, iy, x + 1, iy, x - 1, chop);
    vec3 dy = displaced_difference(planes, slots, (iy + 1) & mask, x, (iy - 1) & mask, x, chop);
    tangents t = {vec3_of(1.0f + dx.x * scale, dx.y * scale, dx.z * scale),
                  vec3_of(dy.x * scale, 1.0f + dy.y * scale, dy.z * scale)};
    return t;
}

inline tangents surface_tangents(__global const cfloat* planes, __constant int* slots, int iy, int x, float chop,
                                 float spacing, int spectral) {
    if (spectral) return spectral_tangents(planes, slots, iy, x, chop);
    return difference_tangents(planes, slots, iy, x, chop, spacing);
}

/* J = (1 + chop dDx/dx)(1 + chop dDy/dy) - chop^2 (dDx/dy)(dDy/dx) = z of tx x ty. */
inline real jacobian_of(tangents t) { return t.tx.x * t.ty.y - t.tx.y * t.ty.x; }

inline vec3 unit_normal(tangents t) {
    vec3 n = vec3_of(t.tx.y * t.ty.z - t.tx.z * t.ty.y, t.tx.z * t.ty.x - t.tx.x * t.ty.z, jacobian_of(t));
    real inverse_length = 1.0f / sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
    return vec3_of(n.x * inverse_length, n.y * inverse_length, n.z * inverse_length);
}
