/* The requested outputs of cascades from their transformed fields (fields.h). Global size (N / WC_LANES, N,
   cascades). Layouts per cascade: height, jacobian, foam (N, N); displacement (N, N, 3) = (chop Dx, chop Dy, h);
   normal (N, N, 3); the cascades' one after another. Outputs are float32, or float16 rounded to nearest even
   (numpy's astype) when as_half. */
#include "evolve.h"
#include "foam.h"
#include "normals.h"

/* WC_HEIGHT, WC_DISPLACEMENT, WC_NORMAL, WC_JACOBIAN, WC_FOAM: the output bits, from whitecap.schema (-D). */

/* out[i + l] = lane l. */
inline void store1(__global float* out, size_t i, real v, int as_half) {
    if (as_half)
        vstore_half_real(v, 0, (__global half*)out + i);
    else
        vstream_real(v, 0, out + i);
}

inline void store_float3(__global float* out, size_t i, float3 v, int as_half) {
    if (as_half)
        vstore_half3_rte(v, i, (__global half*)out);
    else
        vstore3(v, i, out);
}

/* out[3 (i + l) + c] = component c of lane l. */
inline void store3(__global float* out, size_t i, vec3 v, int as_half) {
#if WC_LANES == 1
    store_float3(out, i, (float3)(v.x, v.y, v.z), as_half);
#else
    /* the 24 interleaved floats as 16 + 8, by shuffles rather than a store per lane */
    float16 head = (float16)(v.x.s0, v.y.s0, v.z.s0, v.x.s1, v.y.s1, v.z.s1, v.x.s2, v.y.s2, v.z.s2, v.x.s3, v.y.s3,
                             v.z.s3, v.x.s4, v.y.s4, v.z.s4, v.x.s5);
    float8 tail = (float8)(v.y.s5, v.z.s5, v.x.s6, v.y.s6, v.z.s6, v.x.s7, v.y.s7, v.z.s7);
    size_t at = 3 * i; /* in elements of the output's type */
    if (as_half) {
        wc_store_half16_rte(head, 0, (__global half*)out + at);
        wc_store_half8_rte(tail, 0, (__global half*)out + at + 16);
    } else {
        wc_stream8(head.lo, 0, out + at), wc_stream8(head.hi, 1, out + at), wc_stream8(tail, 2, out + at);
    }
#endif
}

/* foam_mix = (a_t, w0, w1): foam = max(a_t (w0 F0 + w1 F1), s(J(t))), J of the whole surface's strain (foam.h),
   on cascade 0 alone. Cascade first + c reads fields + c cascade_stride. */
__kernel WC_TEXELS
void assemble_surface(__global const float* fields, const int cascade_stride, __constant cascade_grid* grids,
                      const int first, __constant int* slots, const float chop, const int spectral,
                      const int outputs, const int as_half, const float2 range, const float4 foam_mix,
                      __global const float* strain, __global const float* history0,
                      __global const float* history1, __global float* height, __global float* displacement,
                      __global float* normal, __global float* jacobian, __global float* foam) {
    int x = get_global_id(0) * WC_LANES, iy = get_global_id(1), c = get_global_id(2), i = iy * WC_N + x;
    size_t at = (size_t)c * WC_N * WC_N; /* this cascade's first texel in the outputs */
    fields += (size_t)c * cascade_stride;
    real h = field_at(fields, slots, 0, iy, x);
    if (outputs & WC_HEIGHT) store1(height, at + i, h, as_half);
    if (outputs & WC_DISPLACEMENT)
        store3(displacement, at + i,
               vec3_of(chop * field_at(fields, slots, 1, iy, x), chop * field_at(fields, slots, 2, iy, x), h), as_half);
    if ((outputs & WC_FOAM) && first + c == 0) {
        real history = foam_mix.y * vload_real(0, history0 + i) + foam_mix.z * vload_real(0, history1 + i);
        store1(foam, i, fmax_real(foam_mix.x * history, breaking(whole_jacobian(strain, i), range)), as_half);
    }
    if (!(outputs & (WC_NORMAL | WC_JACOBIAN))) return;
    tangents t = tangents_of(surface_gradient(fields, slots, iy, x, chop, grids[first + c].spacing, spectral));
    if (outputs & WC_NORMAL) store3(normal, at + i, unit_normal(t), as_half);
    if (outputs & WC_JACOBIAN) store1(jacobian, at + i, jacobian_of(t), as_half);
}
