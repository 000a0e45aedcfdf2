/* polvis_kern_sse2.c - the per-block kernels with SSE2, 2 pixels per vector (polvis_simd.h). The
 * source of the kernels is polvis_kern.h and, for the filter images, polvis_filtkern.h; this file maps
 * their vector operations onto SSE2.
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_simd.h"

#if POLVIS__HAVE_X86 && defined(__SSE2__)
#include <emmintrin.h>

#define KW 2
typedef __m128d kvd;
typedef __m128i kvi;
#define POLVIS__K(name) name##_sse2
#define k_set1(x) _mm_set1_pd(x)
#define k_zero() _mm_setzero_pd()
#define k_add(a, b) _mm_add_pd(a, b)
#define k_sub(a, b) _mm_sub_pd(a, b)
#define k_mul(a, b) _mm_mul_pd(a, b)
#define k_div(a, b) _mm_div_pd(a, b)
#define k_sqrt(a) _mm_sqrt_pd(a)
#define k_and(a, b) _mm_and_pd(a, b)
#define k_xor(a, b) _mm_xor_pd(a, b)
#define k_or(a, b) _mm_or_pd(a, b)
#define k_min(a, b) _mm_min_pd(a, b)
#define k_lt(a, b) _mm_cmplt_pd(a, b)
#define k_gt(a, b) _mm_cmpgt_pd(a, b)
#define k_le(a, b) _mm_cmple_pd(a, b)
#define k_eq(a, b) _mm_cmpeq_pd(a, b)
#define k_loadu(p) _mm_loadu_pd(p)
#define k_storeu(p, a) _mm_storeu_pd(p, a)
#define k_lanes(t) _mm_set_pd((t)[1], (t)[0])
#define k_i_set1(x) _mm_set1_epi64x(x)
#define k_i_and(a, b) _mm_and_si128(a, b)
#define k_i_or(a, b) _mm_or_si128(a, b)
#define k_i_andnot(a, b) _mm_andnot_si128(a, b)
#define k_castpd_i(a) _mm_castpd_si128(a)
#define k_casti_pd(a) _mm_castsi128_pd(a)
#define k_i_storeu(p, a) _mm_storeu_si128((__m128i *)(void *)(p), a)

#include "polvis_kern.h"
#include "polvis_filtkern.h"
#include "polvis_wheelkern.h"

#else
typedef int polvis__kern_sse2_unused; /* ISO C: a translation unit is not empty */
#endif
