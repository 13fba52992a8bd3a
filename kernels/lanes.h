/* The kernels' real type: WC_LANES (8) adjacent values per work-item as one vector (one line or wave vector
   per lane), or a scalar for WC_LANES 1; its loads, stores and the few math functions over it.
   PoCL's CPU device calls its library's vload8, vstore8, vstore_half8_rte, fabs, copysign, sqrt and rsqrt
   out of line, a call per vector operation, which also stops LLVM scheduling across them; under clang these
   are plain loads, stores, bit operations and per-lane LLVM sqrt instead (the same bits), which it inlines. */
#ifndef WHITECAP_LANES_H
#define WHITECAP_LANES_H

#ifndef WC_STREAM
#define WC_STREAM 0
#endif

/* For the small helpers of the per-texel passes that PoCL would otherwise call, their structs passed through memory */
#ifdef __clang__
#define WC_INLINE __attribute__((always_inline)) inline
#else
#define WC_INLINE inline
#endif

#if WC_LANES == 8
typedef float8 real;
typedef double8 dreal;
#define convert_real convert_float8

#ifdef __clang__
#define WC_PLAIN __attribute__((overloadable, always_inline)) inline
typedef float8 wc_float8_at4 __attribute__((aligned(4)));
typedef float16 wc_float16_at4 __attribute__((aligned(4)));
typedef double8 wc_double8_at8 __attribute__((aligned(8)));
typedef ulong8 wc_ulong8_at8 __attribute__((aligned(8)));

/* vloadn / vstoren: elements p[n offset] ... p[n offset + n - 1] */
WC_PLAIN float8 wc_load8(size_t offset, const __global float* p) { return *(const __global wc_float8_at4*)(p + 8 * offset); }
WC_PLAIN float8 wc_load8(size_t offset, const __private float* p) { return *(const __private wc_float8_at4*)(p + 8 * offset); }
WC_PLAIN double8 wc_load8(size_t offset, const __global double* p) { return *(const __global wc_double8_at8*)(p + 8 * offset); }
WC_PLAIN float16 wc_load16(size_t offset, const __global float* p) { return *(const __global wc_float16_at4*)(p + 16 * offset); }
WC_PLAIN void wc_store8(float8 v, size_t offset, __global float* p) { *(__global wc_float8_at4*)(p + 8 * offset) = v; }
WC_PLAIN void wc_store8(ulong8 v, size_t offset, __global ulong* p) { *(__global wc_ulong8_at8*)(p + 8 * offset) = v; }
WC_PLAIN void wc_store16(float16 v, size_t offset, __global float* p) { *(__global wc_float16_at4*)(p + 16 * offset) = v; }

/* Stores of whole lines in the order a thread writes them, that nothing reads again while they could be in its
   caches: with WC_STREAM (a large grid) they bypass the caches, sparing the read of each line that a plain store
   makes first. p + n offset must be aligned to the vector (32 bytes for float8, 64 for ulong8). */
#if WC_STREAM
#define WC_STREAMED(vector, v, at) __builtin_nontemporal_store(v, (__global vector*)(at))
#else
#define WC_STREAMED(vector, v, at) (*(__global vector*)(at) = (v))
#endif
WC_PLAIN void wc_stream8(float8 v, size_t offset, __global float* p) { WC_STREAMED(float8, v, p + 8 * offset); }
WC_PLAIN void wc_stream8(ulong8 v, size_t offset, __global ulong* p) { WC_STREAMED(ulong8, v, p + 8 * offset); }

/* (a0, b0, a1, b1, ..., a7, b7) */
WC_PLAIN float16 wc_interleave(float8 a, float8 b) {
    return __builtin_shufflevector(a, b, 0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15);
}

WC_PLAIN float8 wc_fabs(float8 x) { return as_float8(as_uint8(x) & 0x7fffffffu); }
WC_PLAIN double8 wc_fabs(double8 x) { return as_double8(as_ulong8(x) & 0x7fffffffffffffffUL); }
/* |magnitude| with the sign of each lane of sign */
WC_PLAIN float8 wc_copysign(float magnitude, float8 sign) {
    return as_float8((as_uint8(sign) & 0x80000000u) | (as_uint(magnitude) & 0x7fffffffu));
}
/* as PoCL's fmax and clamp on x86 (maxps, minps): b where equal, the other operand where one is a NaN */
WC_PLAIN float8 wc_fmax(float8 a, float8 b) { return a > b || b != b ? a : b; }
WC_PLAIN float8 wc_clamp(float8 x, float lo, float hi) {
    float8 low = x > lo ? x : lo;
    return low < hi ? low : hi;
}
WC_PLAIN float8 wc_sqrt(float8 x) {
    return (float8)(__builtin_sqrtf(x.s0), __builtin_sqrtf(x.s1), __builtin_sqrtf(x.s2), __builtin_sqrtf(x.s3),
                    __builtin_sqrtf(x.s4), __builtin_sqrtf(x.s5), __builtin_sqrtf(x.s6), __builtin_sqrtf(x.s7));
}

#ifdef __F16C__
typedef short8 wc_short8_at2 __attribute__((aligned(2)));
/* float to half rounded to nearest even (imm 0), as vstore_halfn_rte */
WC_PLAIN void wc_store_half8_rte(float8 v, size_t offset, __global half* p) {
    *(__global wc_short8_at2*)(p + 8 * offset) = __builtin_ia32_vcvtps2ph256(v, 0);
}
WC_PLAIN void wc_store_half16_rte(float16 v, size_t offset, __global half* p) {
    wc_store_half8_rte(v.lo, 2 * offset, p);
    wc_store_half8_rte(v.hi, 2 * offset + 1, p);
}
#else
#define wc_store_half8_rte vstore_half8_rte
#define wc_store_half16_rte vstore_half16_rte
#endif

#else /* other compilers inline their builtins, or should */
#define wc_load8 vload8
#define wc_load16 vload16
#define wc_store8 vstore8
#define wc_store16 vstore16
#define wc_stream8 vstore8
#define wc_store_half8_rte vstore_half8_rte
#define wc_store_half16_rte vstore_half16_rte
#define wc_interleave(a, b) shuffle2(a, b, (uint16)(0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15))
#define wc_fabs fabs
#define wc_copysign(magnitude, sign) copysign((real)(magnitude), sign)
#define wc_sqrt sqrt
#define wc_fmax fmax
#define wc_clamp clamp
#endif

#define vload_real wc_load8
#define vload_dreal wc_load8
#define vstore_real wc_store8
#define vstore_half_real wc_store_half8_rte
#define vstream_real wc_stream8
#define fabs_real wc_fabs
#define copysign_real wc_copysign
#define sqrt_real wc_sqrt
#define fmax_real wc_fmax
#define clamp_real wc_clamp

#else
typedef float real;
typedef double dreal;
#define convert_real convert_float
#define vload_real(offset, p) ((p)[offset])
#define vload_dreal(offset, p) ((p)[offset])
#define vstore_real(v, offset, p) ((p)[offset] = (v))
#define vstore_half_real vstore_half_rte
#define vstream_real vstore_real
#define fabs_real fabs
#define copysign_real copysign
#define sqrt_real sqrt
#define fmax_real fmax
#define clamp_real clamp
#endif

/* A per-texel kernel whose work-item takes WC_LANES texels as one `real`: told so, a compiler that also
   vectorises across work-items (Intel's CPU runtime: 16 work-items of float8 by gathers and scatters, 3-6x
   slower) leaves it as written. PoCL takes the hint and changes nothing. */
#define WC_TEXELS __attribute__((vec_type_hint(real)))

#endif
