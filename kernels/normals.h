/* Tangents, normals and the Jacobian of the displaced surface (x + chop Dx, y + chop Dy, h), MATH.md §Normals:
   spectrally from the derivative fields, or by central periodic differences of the displaced grid.
   Each work-item takes WC_LANES consecutive x of one row (complex.h). */
#ifndef WHITECAP_NORMALS_H
#define WHITECAP_NORMALS_H
#include "fields.h"

typedef struct {
    real x, y, z;
} vec3;

WC_INLINE vec3 vec3_of(real x, real y, real z) {
    vec3 v = {x, y, z};
    return v;
}

/* The derivatives of the displacement (chop Dx, chop Dy, h) along x and y, as differences dx, dy and their
   common factor scale (1 when spectral): the tangents less (1, 0, 0) and (0, 1, 0). foam.cl's strain is
   its horizontal part. */
typedef struct {
    vec3 dx, dy;
    float scale;
} gradient;

WC_INLINE gradient spectral_gradient(__global const float* fields, __constant int* slots, int iy, int x, float chop) {
    real dxx = chop * field_at(fields, slots, 5, iy, x), dyy = chop * field_at(fields, slots, 6, iy, x);
    real dxy = chop * field_at(fields, slots, 7, iy, x);
    gradient g = {vec3_of(dxx, dxy, field_at(fields, slots, 3, iy, x)),
                  vec3_of(dxy, dyy, field_at(fields, slots, 4, iy, x)), 1.0f};
    return g;
}

/* The displaced position at (ahead) minus at (behind), over rows and first x. */
WC_INLINE vec3 displaced_difference(__global const float* fields, __constant int* slots, int row_ahead, int x_ahead,
                                 int row_behind, int x_behind, float chop) {
    real dx = field_at(fields, slots, 1, row_ahead, x_ahead) - field_at(fields, slots, 1, row_behind, x_behind);
    real dy = field_at(fields, slots, 2, row_ahead, x_ahead) - field_at(fields, slots, 2, row_behind, x_behind);
    real dh = field_at(fields, slots, 0, row_ahead, x_ahead) - field_at(fields, slots, 0, row_behind, x_behind);
    return vec3_of(chop * dx, chop * dy, dh);
}

/* Central periodic differences of the displaced grid. */
WC_INLINE gradient difference_gradient(__global const float* fields, __constant int* slots, int iy, int x, float chop,
                                    float spacing) {
    int mask = WC_N - 1;
    gradient g = {displaced_difference(fields, slots, iy, x + 1, iy, x - 1, chop),
                  displaced_difference(fields, slots, (iy + 1) & mask, x, (iy - 1) & mask, x, chop), 0.5f / spacing};
    return g;
}

WC_INLINE gradient surface_gradient(__global const float* fields, __constant int* slots, int iy, int x, float chop,
                                 float spacing, int spectral) {
    if (spectral) return spectral_gradient(fields, slots, iy, x, chop);
    return difference_gradient(fields, slots, iy, x, chop, spacing);
}

typedef struct {
    vec3 tx, ty; /* d/dx and d/dy of the displaced position */
} tangents;

WC_INLINE tangents tangents_of(gradient g) {
    tangents t = {vec3_of(1.0f + g.dx.x * g.scale, g.dx.y * g.scale, g.dx.z * g.scale),
                  vec3_of(g.dy.x * g.scale, 1.0f + g.dy.y * g.scale, g.dy.z * g.scale)};
    return t;
}

/* J = (1 + chop dDx/dx)(1 + chop dDy/dy) - chop^2 (dDx/dy)(dDy/dx) = z of tx x ty. */
WC_INLINE real jacobian_of(tangents t) { return t.tx.x * t.ty.y - t.tx.y * t.ty.x; }

WC_INLINE vec3 unit_normal(tangents t) {
    vec3 n = vec3_of(t.tx.y * t.ty.z - t.tx.z * t.ty.y, t.tx.z * t.ty.x - t.tx.x * t.ty.z, jacobian_of(t));
    real inverse_length = 1.0f / sqrt_real(n.x * n.x + n.y * n.y + n.z * n.z);
    return vec3_of(n.x * inverse_length, n.y * inverse_length, n.z * inverse_length);
}

#endif
