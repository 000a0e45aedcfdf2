/* polvis_filtkern.h - the per-channel kernel of the filter images (polvis_filter.c): the transmitted
 * intensity of spec 1.1 section 16.1-16.3 and the intensity maps of spec 1.2 section 23.1, for a block
 * of pixels of one channel. Not installed.
 *
 * The first part holds what every form shares: the filter as the kernels take it, the rule per pixel
 * (polvis__transmit_of, which polvis_filter_intensity evaluates too) and the reading of the components a
 * formula needs (polvis_reduce.h's polvis__load; an absent component is 0, S3 is read with the
 * handedness sign of spec 2.5). polvis_filter.c includes it for the scalar form.
 *
 * The second part, compiled only where KW is defined, is the vector form, written once for any vector
 * width: polvis_kern_sse2.c (KW 2) and polvis_kern_avx2.c (KW 4, -mavx2) include this file after
 * polvis_kern.h, with its k_* operations. One loop per formula (no test per pixel); each lane evaluates
 * polvis__transmit_of's IEEE binary64 operations on the same operands in the same order (no FMA:
 * -ffp-contract=off, and -mavx2 does not enable it), so each lane is the scalar result bit for bit. The
 * pixels after the last whole vector take the scalar rule. The loads of a whole block have a constant
 * trip count, which the compiler vectorises. tests/unit/test_filter_render.c checks every form against
 * the rule pixel by pixel.
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef POLVIS_FILTKERN_H
#define POLVIS_FILTKERN_H

#include "polvis_reduce.h"

/* A filter (polvis_filter_params, checked): c2 and s2 are cos 2theta and sin 2theta of (16.1), k the
 * exposure. I = a0*S0 + a1*S1 + a2*S2 + a3*S3 is NOT how it is evaluated (the written order of
 * 16.1-16.2 is). */
typedef struct polvis__filt {
    uint32_t filter;
    double c2, s2;
    double k;
} polvis__filt;

/* The rule: the transmitted intensity of one Stokes vector through filter `filter` (f's, or a
 * constant, so that a loop of one formula has no test per pixel). */
static POLVIS__INLINE double polvis__transmit_of(uint32_t filter, const polvis__filt *f, double s0,
                                                 double s1, double s2, double s3)
{
    switch (filter) {
    case POLVIS_FILTER_LINEAR: return ((s0 + s1 * f->c2) + s2 * f->s2) * 0.5;     /* (16.1) */
    case POLVIS_FILTER_CIRCULAR_RIGHT: return (s0 + s3) * 0.5;                     /* (16.2) */
    case POLVIS_FILTER_CIRCULAR_LEFT: return (s0 - s3) * 0.5;                      /* (16.2) */
    case POLVIS_FILTER_IMAX: return (s0 + sqrt(s1 * s1 + s2 * s2)) * 0.5;          /* (23.1) */
    case POLVIS_FILTER_IMIN:
    case POLVIS_FILTER_DIFFUSE: return (s0 - sqrt(s1 * s1 + s2 * s2)) * 0.5;       /* (23.1) */
    case POLVIS_FILTER_SPECULAR: return sqrt(s1 * s1 + s2 * s2);                   /* (23.1) */
    default: return s0;                                                            /* (16.3) */
    }
}

/* The components (bit k = S_k) that the formula of polvis__transmit_of reads. */
static POLVIS__INLINE unsigned polvis__filter_needs(uint32_t filter)
{
    switch (filter) {
    case POLVIS_FILTER_NONE: return 1u;
    case POLVIS_FILTER_CIRCULAR_RIGHT:
    case POLVIS_FILTER_CIRCULAR_LEFT: return 9u;
    case POLVIS_FILTER_SPECULAR: return 6u;
    default: return 7u; /* LINEAR, IMAX, IMIN, DIFFUSE */
    }
}

/* The components the filter needs of channel i, n pixels of row y from column x0, into buf: an absent
 * one 0, S3 negated for a left-handed layout (spec 2.5, the scalar -x). Components not needed are not
 * read, and buf[k] is not written. */
static POLVIS__INLINE void polvis__filter_load(const polvis_layout *lay, uint32_t filter,
                                               const polvis_plane *planes, uint32_t i, uint32_t x0,
                                               uint32_t y, size_t n, double buf[4][POLVIS__BLOCK])
{
    const unsigned need = polvis__filter_needs(filter);
    size_t p;
    uint32_t k;
    for (k = 0; k < 4; k++) {
        const int32_t idx = lay->index[(size_t)k * lay->n + i];
        if ((need & (1u << k)) == 0u)
            continue;
        if (idx < 0) {
            for (p = 0; p < n; p++)
                buf[k][p] = 0.0;
        } else {
            polvis__load(&planes[idx], x0, y, n, buf[k]);
            if (k == 3 && lay->handedness < 0)
                for (p = 0; p < n; p++)
                    buf[3][p] = -buf[3][p];
        }
    }
}

/* The rule for pixels p0..n-1 of the components in b into t, a component the formula does not read
 * passed as 0 (not read). With a constant filter, the switch of polvis__transmit_of is resolved
 * before the loop: polvis_filter.c's scalar form calls it so, once per formula. */
static POLVIS__INLINE void polvis__transmit_run(uint32_t filter, const polvis__filt *f,
                                                const double b[4][POLVIS__BLOCK], size_t p0, size_t n,
                                                double *t)
{
    const unsigned need = polvis__filter_needs(filter);
    size_t p;
    for (p = p0; p < n; p++)
        t[p] = polvis__transmit_of(filter, f, need & 1u ? b[0][p] : 0.0, need & 2u ? b[1][p] : 0.0,
                                   need & 4u ? b[2][p] : 0.0, need & 8u ? b[3][p] : 0.0);
}

#if POLVIS__HAVE_X86
/* The vector forms (second part): the intensity of channel i of n <= POLVIS__BLOCK pixels of row y
 * from x0 into t[0..n-1], as polvis_filter.c's scalar polvis__channel_block. */
void polvis__filter_channel_sse2(const polvis_layout *lay, const polvis__filt *f, const polvis_plane *planes,
                                 uint32_t i, uint32_t x0, uint32_t y, size_t n, double *t);
void polvis__filter_channel_avx2(const polvis_layout *lay, const polvis__filt *f, const polvis_plane *planes,
                                 uint32_t i, uint32_t x0, uint32_t y, size_t n, double *t);
#endif

#if defined(KW)
/* ---- The vector form ------------------------------------------------------------------------------ */

/* sqrt(s1 * s1 + s2 * s2) of (23.1) for the lanes from pixel p. */
static POLVIS__INLINE kvd polvis__fk_lin(const double b[4][POLVIS__BLOCK], size_t p)
{
    const kvd s1 = k_loadu(b[1] + p), s2 = k_loadu(b[2] + p);
    return k_sqrt(k_add(k_mul(s1, s1), k_mul(s2, s2)));
}

/* The formula of f->filter over the components in b, whole vectors, then the rest by the
 * rule: each lane's operations those of polvis__transmit_of, in its order. */
static POLVIS__INLINE void polvis__fk_formula(const polvis__filt *f, const double b[4][POLVIS__BLOCK],
                                              size_t n, double *t)
{
    const kvd half = k_set1(0.5), c2 = k_set1(f->c2), s2 = k_set1(f->s2);
    size_t p = 0, m = n - n % KW;
    switch (f->filter) {
    case POLVIS_FILTER_NONE: /* S0 itself (a copy in L1: a load into t could not be vectorised, t might
                              * alias the plane) */
        for (; p < m; p += KW)
            k_storeu(t + p, k_loadu(b[0] + p));
        break;
    case POLVIS_FILTER_LINEAR:
        for (; p < m; p += KW)
            k_storeu(t + p, k_mul(k_add(k_add(k_loadu(b[0] + p), k_mul(k_loadu(b[1] + p), c2)),
                                        k_mul(k_loadu(b[2] + p), s2)), half));
        break;
    case POLVIS_FILTER_CIRCULAR_RIGHT:
        for (; p < m; p += KW)
            k_storeu(t + p, k_mul(k_add(k_loadu(b[0] + p), k_loadu(b[3] + p)), half));
        break;
    case POLVIS_FILTER_CIRCULAR_LEFT:
        for (; p < m; p += KW)
            k_storeu(t + p, k_mul(k_sub(k_loadu(b[0] + p), k_loadu(b[3] + p)), half));
        break;
    case POLVIS_FILTER_IMAX:
        for (; p < m; p += KW)
            k_storeu(t + p, k_mul(k_add(k_loadu(b[0] + p), polvis__fk_lin(b, p)), half));
        break;
    case POLVIS_FILTER_SPECULAR:
        for (; p < m; p += KW)
            k_storeu(t + p, polvis__fk_lin(b, p));
        break;
    default: /* IMIN, DIFFUSE */
        for (; p < m; p += KW)
            k_storeu(t + p, k_mul(k_sub(k_loadu(b[0] + p), polvis__fk_lin(b, p)), half));
        break;
    }
    polvis__transmit_run(f->filter, f, b, p, n, t);
}

static POLVIS__INLINE void polvis__fk_channel_n(const polvis_layout *lay, const polvis__filt *f,
                                                const polvis_plane *planes, uint32_t i, uint32_t x0,
                                                uint32_t y, size_t n, double *t)
{
    double b[4][POLVIS__BLOCK];
    polvis__filter_load(lay, f->filter, planes, i, x0, y, n, b);
    polvis__fk_formula(f, (const double(*)[POLVIS__BLOCK])b, n, t);
}

void POLVIS__K(polvis__filter_channel)(const polvis_layout *lay, const polvis__filt *f,
                                       const polvis_plane *planes, uint32_t i, uint32_t x0, uint32_t y,
                                       size_t n, double *t)
{
    if (n == POLVIS__BLOCK) /* a constant trip count: the loads are vectorised */
        polvis__fk_channel_n(lay, f, planes, i, x0, y, POLVIS__BLOCK, t);
    else
        polvis__fk_channel_n(lay, f, planes, i, x0, y, n, t);
}
#endif /* KW */

#endif /* POLVIS_FILTKERN_H */
