/* polvis_reduce.h - the per-block reduction kernel (spec 4.5, 9.1, with 2.3, 2.5 and 10), as plain C.
 * Not installed.
 *
 * Included by polvis_weights.c, whose polvis__reduce_block is the reference (scalar) form, and by
 * polvis_kern_avx2.c, which compiles the very same source with -mavx2 as the AVX2 form (polvis_simd.h):
 * the per-pixel loops over a block are element-wise (no sum runs across pixels), so the compiler's
 * vectorisation evaluates each pixel's operations as written, in IEEE binary64 without contraction
 * (-ffp-contract=off, no -ffast-math): the AVX2 form equals the reference bit for bit, and
 * tests/unit/test_simd_reduce.c checks it. The sanity causes use polvis_sanity.h's SSE2 form. A block
 * goes out as the AoS records of polvis_reduce or, for polvis_render's vector forms, as the arrays of a
 * polvis__soa (polvis_simd.h) that the shading kernels read: the same values.
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef POLVIS_REDUCE_H
#define POLVIS_REDUCE_H

#include "polvis_internal.h"
#include "polvis_sanity.h"
#include "polvis_simd.h"

/* ---- Reading samples (spec 2.3) ---------------------------------------------------------------- */

/* n samples of row y from column x0 into dst (exact conversion to binary64). A plane whose x_stride
 * is its sample size (planar rows) takes a unit-stride loop; the values are the same. */
static POLVIS__INLINE void polvis__load(const polvis_plane *pl, uint32_t x0, uint32_t y, size_t n,
                                        double *dst)
{
    const char *p = (const char *)pl->data + ((ptrdiff_t)y * pl->y_stride
                                              + (ptrdiff_t)x0 * pl->x_stride);
    const ptrdiff_t xs = pl->x_stride;
    size_t i;
    switch (pl->type) {
    case POLVIS_SAMPLE_HALF:
        for (i = 0; i < n; i++, p += xs) {
            uint16_t h;
            memcpy(&h, p, sizeof h);
            dst[i] = polvis__half_to_double(h);
        }
        break;
    case POLVIS_SAMPLE_FLOAT:
        if (xs == (ptrdiff_t)sizeof(float)) {
            for (i = 0; i < n; i++) {
                float f;
                memcpy(&f, p + i * sizeof f, sizeof f);
                dst[i] = (double)f;
            }
        } else {
            for (i = 0; i < n; i++, p += xs) {
                float f;
                memcpy(&f, p, sizeof f);
                dst[i] = (double)f;
            }
        }
        break;
    case POLVIS_SAMPLE_DOUBLE:
        if (xs == (ptrdiff_t)sizeof(double)) {
            memcpy(dst, p, n * sizeof *dst);
        } else {
            for (i = 0; i < n; i++, p += xs)
                memcpy(&dst[i], p, sizeof dst[i]);
        }
        break;
    default: /* POLVIS_SAMPLE_UINT, taken as-is (spec R14) */
        for (i = 0; i < n; i++, p += xs) {
            uint32_t u;
            memcpy(&u, p, sizeof u);
            dst[i] = (double)u;
        }
        break;
    }
}


/* ---- Reduction (spec 4.5 and 9.1, with 2.5 and 10) ------------------------------------------------ */

/* The reduced records of n pixels: acc / W and yacc / sum c (spec 4.5, 9.1), and the pixel causes
 * from the channel causes seen (spec 10.2) when causes != NULL. */
static POLVIS__INLINE void polvis__store_n(const polvis__red *red, double acc[4][POLVIS__BLOCK],
                                           const double *yacc, const uint64_t *seen, size_t n,
                                           double *reduced, uint8_t *causes)
{
    const polvis_layout *lay = red->lay;
    size_t p;
    if (red->w_inv != 0.0) {
        const double wv = red->w_inv;
        for (p = 0; p < n; p++) {
            double *r = reduced + p * POLVIS_REDUCED_STRIDE;
            r[0] = acc[0][p] * wv;
            r[1] = acc[1][p] * wv;
            r[2] = acc[2][p] * wv;
            r[3] = acc[3][p] * wv;
        }
    } else {
        const double ws = lay->w_sum;
        for (p = 0; p < n; p++) {
            double *r = reduced + p * POLVIS_REDUCED_STRIDE;
            r[0] = acc[0][p] / ws;
            r[1] = acc[1][p] / ws;
            r[2] = acc[2][p] / ws;
            r[3] = acc[3][p] / ws;
        }
    }
    if (red->c_inv != 0.0) {
        const double cv = red->c_inv;
        for (p = 0; p < n; p++)
            reduced[p * POLVIS_REDUCED_STRIDE + 4] = yacc[p] * cv;
    } else {
        const double cs = lay->c_sum;
        for (p = 0; p < n; p++)
            reduced[p * POLVIS_REDUCED_STRIDE + 4] = yacc[p] / cs;
    }
    if (causes != NULL)
        for (p = 0; p < n; p++)
            causes[p] = polvis__cause_of_bits(seen[p]);
}

/* The same values as polvis__store_n, in place, as the arrays of a polvis__soa whose v[0..3] are acc
 * and v[4] yacc, padded with zeros to POLVIS__BLOCK, w not filled (polvis__soa_load's layout, without
 * the records in between). */
static POLVIS__INLINE void polvis__store_soa(const polvis__red *red, size_t n, polvis__soa *soa)
{
    const polvis_layout *lay = red->lay;
    size_t p;
    int k;
    for (k = 0; k < 4; k++) {
        double *a = soa->v[k];
        if (red->w_inv != 0.0) {
            const double wv = red->w_inv;
            for (p = 0; p < n && wv != 1.0; p++) /* x * 1 is x (a NaN stays a NaN) */
                a[p] = a[p] * wv;
        } else {
            const double ws = lay->w_sum;
            for (p = 0; p < n; p++)
                a[p] = a[p] / ws;
        }
    }
    if (red->c_inv != 0.0) {
        const double cv = red->c_inv;
        for (p = 0; p < n && cv != 1.0; p++)
            soa->v[4][p] = soa->v[4][p] * cv;
    } else {
        const double cs = lay->c_sum;
        for (p = 0; p < n; p++)
            soa->v[4][p] = soa->v[4][p] / cs;
    }
    for (k = 0; k < POLVIS_REDUCED_STRIDE; k++)
        for (p = n; p < POLVIS__BLOCK; p++)
            soa->v[k][p] = 0.0;
    soa->wheel = POLVIS__NO_WHEEL; /* new pixels: no wheel colour yet */
}

/* One term of the sums of spec 4.5 and 9.1 for n pixels: a[p] = 0.0 + w * s[p] for the first term of a
 * sum (*fresh, then cleared), a[p] += w * s[p] after it. The sum from 0.0, left to right, without a
 * pass that writes the zeros first (0.0 + x is not x for x = -0: it is evaluated). */
static POLVIS__INLINE void polvis__acc(double *a, const double *s, double w, size_t n, int *fresh)
{
    size_t p;
    if (*fresh) {
        for (p = 0; p < n; p++)
            a[p] = 0.0 + w * s[p];
        *fresh = 0;
    } else {
        for (p = 0; p < n; p++)
            a[p] += w * s[p];
    }
}

/* Reduces n <= POLVIS__BLOCK pixels of row y from column x0. Arguments have been checked. The records
 * go to `reduced` (AoS, as polvis_reduce writes them), or, when soa != NULL, to *soa (SoA, as the
 * shading kernels read them; then causes is NULL): the same values.
 *
 * Per channel i (spec order): read S0..S3 (absent: 0), S3 *= h (spec R4), sanity cause (R12), then
 * acc_k += w_i * S_k,i and yacc += c_i * S0_i, sums from 0.0 left to right over the channels of non-zero
 * weight, as the spec's formulas (4.5) and (9.1) say. Without causes, a channel of weights 0 and 0 is
 * not read at all. */
static POLVIS__INLINE void polvis__reduce_n(const polvis__red *red, const polvis_plane *planes,
                                            uint32_t x0, uint32_t y, size_t n, double *reduced,
                                            uint8_t *causes, polvis__soa *soa)
{
    const polvis_layout *lay = red->lay;
    const uint32_t nch = lay->n, comps = lay->components;
    const int32_t *index = lay->index;
    const int negate = lay->handedness < 0;
    double s[4][POLVIS__BLOCK];
    double acc_aos[4][POLVIS__BLOCK], yacc_aos[POLVIS__BLOCK];
    double(*acc)[POLVIS__BLOCK] = soa != NULL ? soa->v : acc_aos;
    double *yacc = soa != NULL ? soa->v[4] : yacc_aos;
    uint64_t seen[POLVIS__BLOCK]; /* bit c: some channel has cause c */
    int zeroed[4] = { 0, 0, 0, 0 }; /* s[k] holds n zeros */
    int fresh[5] = { 1, 1, 1, 1, 1 }; /* acc[k] (yacc for 4) has no term yet */
    uint32_t i, k;
    size_t p;

    if (causes != NULL)
        for (p = 0; p < n; p++)
            seen[p] = 0;
    for (i = 0; i < nch; i++) {
        const double wi = lay->w[i], ci = lay->c[i];
        if (causes == NULL && wi == 0.0 && ci == 0.0)
            continue; /* nothing of this channel reaches the output */
        for (k = 0; k < 4; k++) {
            const int32_t idx = index[(size_t)k * nch + i];
            if (idx >= 0) {
                polvis__load(&planes[idx], x0, y, n, s[k]);
                zeroed[k] = 0;
            } else if (!zeroed[k] && (causes != NULL || (comps & (1u << k)))) {
                for (p = 0; p < n; p++) /* read by the causes or by the sum of component k */
                    s[k][p] = 0.0;
                zeroed[k] = 1;
            }
        }
        if (negate && index[(size_t)3 * nch + i] >= 0)
            for (p = 0; p < n; p++)
                s[3][p] = -s[3][p];
        if (causes != NULL)
            polvis__cause_run(s[0], s[1], s[2], s[3], n, seen);
        /* Spec 4.5 and 9.1: terms of weight 0 are omitted, so a channel outside a CHANNEL or BAND
         * reduction (or of grey weight 0) cannot reach the plot, not even through 0 * NaN. An absent
         * component's sum stays 0 + w * 0 = 0. */
        if (wi != 0.0)
            for (k = 0; k < 4; k++)
                if (comps & (1u << k))
                    polvis__acc(acc[k], s[k], wi, n, &fresh[k]);
        if (ci != 0.0)
            polvis__acc(yacc, s[0], ci, n, &fresh[4]);
    }
    for (k = 0; k < 5; k++) /* sums without a term: 0 */
        if (fresh[k])
            for (p = 0; p < n; p++)
                (k < 4 ? acc[k] : yacc)[p] = 0.0;
    if (soa != NULL)
        polvis__store_soa(red, n, soa);
    else
        polvis__store_n(red, acc, yacc, seen, n, reduced, causes);
}

#endif /* POLVIS_REDUCE_H */
