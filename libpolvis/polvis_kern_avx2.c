/* polvis_kern_avx2.c - the per-block kernels with AVX2, 4 pixels per vector (polvis_simd.h). Built
 * with -mavx2 (libpolvis.mk; not -mfma, and -ffp-contract=off), and called only after
 * polvis__isa_available(POLVIS__ISA_AVX2) said yes. The source of the kernels is polvis_kern.h and, for
 * the filter images, polvis_filtkern.h; this file maps their vector operations onto AVX/AVX2. The
 * comparisons are the ordered, quiet predicates, which give SSE2's cmplt/cmpgt/cmple/cmpeq results for
 * every operand.
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_simd.h"

#if POLVIS__HAVE_X86 && defined(__AVX2__)
#include <immintrin.h>

#define KW 4
typedef __m256d kvd;
typedef __m256i kvi;
#define POLVIS__K(name) name##_avx2
#define k_set1(x) _mm256_set1_pd(x)
#define k_zero() _mm256_setzero_pd()
#define k_add(a, b) _mm256_add_pd(a, b)
#define k_sub(a, b) _mm256_sub_pd(a, b)
#define k_mul(a, b) _mm256_mul_pd(a, b)
#define k_div(a, b) _mm256_div_pd(a, b)
#define k_sqrt(a) _mm256_sqrt_pd(a)
#define k_and(a, b) _mm256_and_pd(a, b)
#define k_xor(a, b) _mm256_xor_pd(a, b)
#define k_or(a, b) _mm256_or_pd(a, b)
#define k_min(a, b) _mm256_min_pd(a, b)
#define k_lt(a, b) _mm256_cmp_pd(a, b, _CMP_LT_OQ)
#define k_gt(a, b) _mm256_cmp_pd(a, b, _CMP_GT_OQ)
#define k_le(a, b) _mm256_cmp_pd(a, b, _CMP_LE_OQ)
#define k_eq(a, b) _mm256_cmp_pd(a, b, _CMP_EQ_OQ)
#define k_loadu(p) _mm256_loadu_pd(p)
#define k_storeu(p, a) _mm256_storeu_pd(p, a)
#define k_lanes(t) _mm256_set_pd((t)[3], (t)[2], (t)[1], (t)[0])
#define k_i_set1(x) _mm256_set1_epi64x(x)
#define k_i_and(a, b) _mm256_and_si256(a, b)
#define k_i_or(a, b) _mm256_or_si256(a, b)
#define k_i_andnot(a, b) _mm256_andnot_si256(a, b)
#define k_castpd_i(a) _mm256_castpd_si256(a)
#define k_casti_pd(a) _mm256_castsi256_pd(a)
#define k_i_storeu(p, a) _mm256_storeu_si256((__m256i *)(void *)(p), a)

#include "polvis_kern.h"
#include "polvis_filtkern.h"
#include "polvis_wheelkern.h"
#include "polvis_reduce.h"

/* polvis__k_enc_y8 of 8 floats, for the tests (polvis_simd.h). */
void polvis__enc_y8_avx2(const float f[8], float y[8])
{
    _mm256_storeu_ps(y, polvis__k_enc_y8(_mm256_loadu_ps(f)));
}

/* The reference reduction (polvis_reduce.h), compiled for AVX2. */
void polvis__reduce_block_avx2(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                               uint32_t y, size_t n, double *reduced, uint8_t *causes)
{
    if (n == POLVIS__BLOCK)
        polvis__reduce_n(red, planes, x0, y, POLVIS__BLOCK, reduced, causes, NULL);
    else
        polvis__reduce_n(red, planes, x0, y, n, reduced, causes, NULL);
}

/* The same records as polvis__reduce_block_avx2, into a polvis__soa (polvis_simd.h). */
void polvis__reduce_block_soa_avx2(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                              uint32_t y, size_t n, polvis__soa *soa)
{
    if (n == POLVIS__BLOCK)
        polvis__reduce_n(red, planes, x0, y, POLVIS__BLOCK, NULL, NULL, soa);
    else
        polvis__reduce_n(red, planes, x0, y, n, NULL, NULL, soa);
}

#elif POLVIS__HAVE_X86
#error "polvis_kern_avx2.c must be compiled with -mavx2 (libpolvis.mk does)"
#else
typedef int polvis__kern_avx2_unused; /* ISO C: a translation unit is not empty */
#endif
