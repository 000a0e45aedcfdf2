/* polvis_kern.h - the vector per-block kernels, written once for any vector width. Not installed.
 *
 * Included by polvis_kern_sse2.c (KW 2) and polvis_kern_avx2.c (KW 4) after they define the
 * vector type kvd (KW doubles), kvi (KW 64-bit integers), the k_* operations and POLVIS__K(name)
 * (the name with the form's suffix). See polvis_simd.h for the contract: each lane evaluates the
 * scalar kernels' IEEE binary64 operations (polvis_weights.c polvis__reduce_n, polvis_sanity.h
 * polvis__cause, polvis_pixel.c polvis__colour/polvis__linear/polvis__encode) on the same operands in
 * the same order. A condition of the scalar code becomes a lane mask: both sides are computed and
 * the scalar result is selected (a side not taken may divide by 0 or take sqrt of NaN; no trap is
 * enabled and the value is discarded). A scalar 0.0 from a branch not taken is and(mask, x), +0.0.
 *
 * Spec sections: 2.3 (samples), 2.5 (handedness), 4.5 and 9.1 (reduction), 5 (R9), 7 (R10), 8 (R11),
 * 9.4, 10 (R12), 11.1 (R13: the AVX2 form polvis__k_encode8, else polvis__encode_rgb); spec 1.1:
 * 17.1 (the component plots S1..S3);
 * spec 1.2: 21.5 (the AoLP modes, with the wheel colours of the block computed first, polvis_wheelkern.h),
 * 22 (palettes) and 24.2 (the noise floor).
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef POLVIS_KERN_H
#define POLVIS_KERN_H

#include "polvis_simd.h"
#include "polvis_sanity.h"

/* ---- Small lane helpers ------------------------------------------------------------------------- */

/* isfinite(x) per lane: |x| <= DBL_MAX (false for NaN and infinities). */
static POLVIS__INLINE kvd polvis__k_finite(kvd x)
{
    const kvd abs_mask = k_casti_pd(k_i_set1(INT64_MAX));
    return k_le(k_and(x, abs_mask), k_set1(DBL_MAX));
}

static POLVIS__INLINE kvd polvis__k_abs(kvd x)
{
    return k_and(x, k_casti_pd(k_i_set1(INT64_MAX)));
}

/* clamp01 (polvis_pixel.c): !(x > 0) -> +0, else x < 1 ? x : 1 (k_min(a, b) is a < b ? a : b). */
static POLVIS__INLINE kvd polvis__k_clamp01(kvd x)
{
    return k_min(k_and(k_gt(x, k_zero()), x), k_set1(1.0));
}

/* min1: x < 1 ? x : 1. */
static POLVIS__INLINE kvd polvis__k_min1(kvd x)
{
    return k_min(x, k_set1(1.0));
}

/* ---- Encoding (polvis_pixel.c polvis__encode, on values already clamped) ------------------------- */

#if KW == 4
/* The rule's y = 255 E(v) + 0.5 of 8 values f of the upper segment (0.0031308 < f <= 1, so 2^-9 <= f),
 * approximated in binary32: f = m 2^e with m in [1, 2), v^(1/2.4) = m^(5/12) 2^(5e/12), m^(5/12) a
 * polynomial of degree 6 in m - 1.5 (interpolation at the Chebyshev nodes), 2^(5e/12) a table of the
 * ten exponents -9..0. Over every binary32 f of the segment the result is within 8.1e-5 of the rule's
 * binary64 y; rounding a double v to f moves y by at most 7e-6 more (y' v <= 112, times 2^-24); both
 * well inside POLVIS__ENC_DELTA (polvis_simd.h; tests/unit/test_simd_encode.c checks the bound on every
 * such f). */

static POLVIS__INLINE __m256 polvis__k_enc_y8(__m256 f)
{
    const __m256i bits = _mm256_castps_si256(f);
    const __m256i e = _mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(127 - 9));
    const __m256 m = _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x7fffff)),
                                                         _mm256_set1_epi32(0x3f800000)));
    const __m256 t = _mm256_sub_ps(m, _mm256_set1_ps(1.5f));
    const __m256 lo = _mm256_setr_ps(0x1.306fe0p-4f, 0x1.965feap-4f, 0x1.0f38fap-3f, 0x1.6a09e6p-3f,
                                     0x1.e3437ep-3f, 0x1.428a30p-2f, 0x1.ae89fap-2f, 0x1.1f59acp-1f);
    const __m256 hi = _mm256_setr_ps(0x1.7f910ep-1f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f);
    const __m256 s = _mm256_blendv_ps(_mm256_permutevar8x32_ps(lo, e), _mm256_permutevar8x32_ps(hi, e),
                                      _mm256_castsi256_ps(_mm256_cmpgt_epi32(e, _mm256_set1_epi32(7))));
    __m256 p = _mm256_set1_ps(-0x1.60c89ep-9f);
    p = _mm256_add_ps(_mm256_mul_ps(p, t), _mm256_set1_ps(0x1.571c1cp-8f));
    p = _mm256_add_ps(_mm256_mul_ps(p, t), _mm256_set1_ps(-0x1.3c0f10p-7f));
    p = _mm256_add_ps(_mm256_mul_ps(p, t), _mm256_set1_ps(0x1.6f6564p-6f));
    p = _mm256_add_ps(_mm256_mul_ps(p, t), _mm256_set1_ps(-0x1.05f58cp-4f));
    p = _mm256_add_ps(_mm256_mul_ps(p, t), _mm256_set1_ps(0x1.50ccccp-2f));
    p = _mm256_add_ps(_mm256_mul_ps(p, t), _mm256_set1_ps(0x1.2f1e22p+0f));
    /* 255 (1.055 p s - 0.055) + 0.5 = 269.025 p s - 13.525, both constants rounded to binary32 */
    return _mm256_sub_ps(_mm256_mul_ps(_mm256_set1_ps(269.025f), _mm256_mul_ps(p, s)),
                         _mm256_set1_ps(13.525f));
}

/* The codes (spec R13) of 8 values already clamped to [0, 1], a (lanes 0-3) and b (4-7), as 8 int32,
 * without tables: the linear segment as the rule writes it; above it floor(y) of polvis__k_enc_y8
 * where that y lies at least POLVIS__ENC_DELTA from an integer, which makes floor(y) the rule's code;
 * the rest (about 0.2 % of such values) get polvis_encode_srgb8, i.e. the rule itself. */
static POLVIS__INLINE __m256i polvis__k_encode8(kvd a, kvd b)
{
    const __m256i bit = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    const int lin = _mm256_movemask_pd(k_le(a, k_set1(0.0031308)))
                    | _mm256_movemask_pd(k_le(b, k_set1(0.0031308))) << 4;
    const __m256i lc = _mm256_setr_m128i(
        _mm256_cvttpd_epi32(k_add(k_mul(k_set1(255.0), k_mul(k_set1(12.92), a)), k_set1(0.5))),
        _mm256_cvttpd_epi32(k_add(k_mul(k_set1(255.0), k_mul(k_set1(12.92), b)), k_set1(0.5))));
    __m256i code, lin32;
    __m256 y, fr;
    int slow, l;
    if (lin == 255) /* all eight on the linear segment (zeros, often) */
        return lc;
    y = polvis__k_enc_y8(_mm256_setr_m128(_mm256_cvtpd_ps(a), _mm256_cvtpd_ps(b)));
    code = _mm256_cvttps_epi32(y); /* y > 10 above the linear segment: truncation is floor */
    fr = _mm256_sub_ps(y, _mm256_cvtepi32_ps(code));
    slow = _mm256_movemask_ps(_mm256_or_ps(
               _mm256_cmp_ps(fr, _mm256_set1_ps(POLVIS__ENC_DELTA), _CMP_LT_OQ),
               _mm256_cmp_ps(fr, _mm256_set1_ps(1.0f - POLVIS__ENC_DELTA), _CMP_GT_OQ)))
           & ~lin;
    lin32 = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(lin), bit), bit);
    code = _mm256_blendv_epi8(code, lc, lin32);
    if (slow != 0) {
        double t[8];
        int32_t out[8];
        k_storeu(t, a);
        k_storeu(t + 4, b);
        _mm256_storeu_si256((__m256i *)(void *)out, code);
        for (l = 0; l < 8; l++)
            if (slow & (1 << l))
                out[l] = polvis_encode_srgb8(t[l]);
        code = _mm256_loadu_si256((const __m256i *)(const void *)out);
    }
    return code;
}

/* The RGB bytes of 4 pixels from their codes (each 0..255): r0 g0 b0 r1 ... b3 into out[0..11]. */
static POLVIS__INLINE void polvis__k_rgb4(__m128i r, __m128i g, __m128i b, uint8_t *out)
{
    const __m128i order = _mm_setr_epi8(0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11, 12, 13, 14, 15);
    const __m128i bytes = _mm_shuffle_epi8(_mm_packus_epi16(_mm_packus_epi32(r, g), _mm_packus_epi32(b, b)),
                                           order); /* r0..r3 g0..g3 b0..b3 b0..b3, then in pixel order */
    const uint32_t tail = (uint32_t)_mm_cvtsi128_si32(_mm_srli_si128(bytes, 8));
    _mm_storel_epi64((__m128i *)(void *)out, bytes);
    memcpy(out + 8, &tail, sizeof tail);
}
#endif


/* ---- Shading (polvis_pixel.c polvis__colour and polvis__linear, then polvis__encode) -------------- */

/* One term of (22.1) for channel i: sign > 0 ? x * kp : sign < 0 ? x * km : 0 (the masks are disjoint). */
static POLVIS__INLINE kvd polvis__k_term(kvd sign, kvd x, double kp, double km)
{
    return k_or(k_and(k_gt(sign, k_zero()), k_mul(x, k_set1(kp))),
                k_and(k_lt(sign, k_zero()), k_mul(x, k_set1(km))));
}

/* Validity (spec 5.1) and the noise floor t of spec 24.2 (polvis__linear: S0 < t gives C = 0, F = 0) as
 * one mask: the floor joins as t <= S0, which for t = 0 leaves the mask unchanged (valid needs S0 > 0)
 * and for a NaN S0 is false as validity is. *l2 receives S1^2 + S2^2, *p = sqrt(l2 + S3^2). */
static POLVIS__INLINE kvd polvis__k_valid(double t, kvd s0, kvd s1, kvd s2, kvd s3, kvd *l2, kvd *p)
{
    *l2 = k_add(k_mul(s1, s1), k_mul(s2, s2));
    *p = k_sqrt(k_add(*l2, k_mul(s3, s3)));
    return k_and(k_and(k_and(k_and(polvis__k_finite(s0), polvis__k_finite(s1)),
                             k_and(polvis__k_finite(s2), polvis__k_finite(s3))),
                       k_and(k_gt(s0, k_zero()), polvis__k_finite(*p))),
                 k_le(k_set1(t), s0));
}

/* Mode 1-4: factor F and colour C of one vector (polvis__colour, with the palette of spec 22 in
 * mode 3), under the mask `valid` of polvis__k_valid. */
static POLVIS__INLINE kvd polvis__k_colour(uint32_t mode, uint32_t palette, kvd valid, kvd l2, kvd p,
                                           kvd s0, kvd s1, kvd s2, kvd s3, kvd c[3])
{
    const kvd zero = k_zero(), one = k_set1(1.0);
    kvd f;
    switch (mode) {
    case POLVIS_MODE_DOP:
        c[0] = one;
        c[1] = c[2] = zero;
        f = polvis__k_min1(k_div(p, s0));
        break;
    case POLVIS_MODE_TOP: {
        const kvd pp = k_gt(p, zero);
        const kvd rl = k_div(k_sqrt(l2), p), rc = k_div(polvis__k_abs(s3), p);
        c[0] = k_and(pp, polvis__k_clamp01(rc));
        c[1] = k_and(pp, polvis__k_clamp01(k_add(rl, rc)));
        c[2] = k_and(pp, polvis__k_clamp01(rl));
        f = polvis__k_min1(k_div(p, s0));
        break;
    }
    case POLVIS_MODE_PLANE: {
        const kvd l = k_sqrt(l2);
        const kvd lp = k_gt(l, zero);
        const kvd u = k_div(polvis__k_abs(s1), l), v = k_div(polvis__k_abs(s2), l);
        const double(*kk)[3] = polvis__palette_k[palette];
        int i;
        for (i = 0; i < 3; i++)
            c[i] = k_and(lp, polvis__k_clamp01(k_add(polvis__k_term(s1, u, kk[0][i], kk[1][i]),
                                                     polvis__k_term(s2, v, kk[2][i], kk[3][i]))));
        f = polvis__k_min1(k_div(l, s0));
        break;
    }
    default: /* CHIRALITY */
        c[2] = k_and(k_gt(s3, zero), one);
        c[0] = c[1] = k_and(k_lt(s3, zero), one);
        f = polvis__k_min1(k_div(polvis__k_abs(s3), s0));
        break;
    }
    c[0] = k_and(valid, c[0]);
    c[1] = k_and(valid, c[1]);
    c[2] = k_and(valid, c[2]);
    return k_and(valid, f);
}

/* Spec 17.1 (polvis__component_colour): F and C of the Stokes component plot `mode` (S1..S3) under the
 * mask `valid`; raw: v = k * Sj, else v = Sj / S0; v = 0 or NaN shows nothing. */
static POLVIS__INLINE kvd polvis__k_component(uint32_t mode, int raw, double k, uint32_t palette, kvd valid,
                                              kvd s0, kvd sj, kvd c[3])
{
    const kvd v = raw ? k_mul(k_set1(k), sj) : k_div(sj, s0);
    const kvd pos = k_and(valid, k_gt(v, k_zero())), neg = k_and(valid, k_lt(v, k_zero()));
    int i;
    if (mode == POLVIS_MODE_S3) { /* + blue, - yellow */
        c[0] = c[1] = k_and(neg, k_set1(1.0));
        c[2] = k_and(pos, k_set1(1.0));
    } else { /* S1: K1+ / K1-, S2: K2+ / K2- of the palette (22.2) */
        const double(*kk)[3] = polvis__palette_k[palette] + 2 * (mode - POLVIS_MODE_S1);
        for (i = 0; i < 3; i++)
            c[i] = k_or(k_and(pos, k_set1(kk[0][i])), k_and(neg, k_set1(kk[1][i])));
    }
    return k_and(k_or(pos, neg), polvis__k_min1(polvis__k_abs(v)));
}

/* Spec 21.5 (polvis__aolp_colour): C = W (w, the wheel colour of these lanes) and F = 1 (AOLP) or
 * min(DoLP, 1) (AOLP_DOLP) where valid and L > 0; else C = 0, F = 0. */
static POLVIS__INLINE kvd polvis__k_aolp(uint32_t mode, kvd valid, kvd l2, kvd s0, const kvd w[3], kvd c[3])
{
    const kvd l = k_sqrt(l2);
    const kvd on = k_and(valid, k_gt(l, k_zero()));
    c[0] = k_and(on, w[0]);
    c[1] = k_and(on, w[1]);
    c[2] = k_and(on, w[2]);
    return k_and(on, mode == POLVIS_MODE_AOLP ? k_set1(1.0) : polvis__k_min1(k_div(l, s0)));
}

/* F and C of every mode but SANITY (polvis__mode_cf) for the lanes from pixel p of soa. */
static POLVIS__INLINE kvd polvis__k_mode_cf(const polvis_render_params *params, const polvis__soa *soa,
                                            size_t p, kvd c[3])
{
    const kvd s0 = k_loadu(soa->v[0] + p), s1 = k_loadu(soa->v[1] + p);
    const kvd s2 = k_loadu(soa->v[2] + p), s3 = k_loadu(soa->v[3] + p);
    const uint32_t mode = params->mode;
    kvd l2, pp, valid;
    valid = polvis__k_valid(params->min_s0, s0, s1, s2, s3, &l2, &pp);
    if (mode >= POLVIS_MODE_AOLP) {
        kvd w[3];
        w[0] = k_loadu(soa->w[0] + p);
        w[1] = k_loadu(soa->w[1] + p);
        w[2] = k_loadu(soa->w[2] + p);
        return polvis__k_aolp(mode, valid, l2, s0, w, c);
    }
    if (mode >= POLVIS_MODE_S1)
        return polvis__k_component(mode, (params->flags & POLVIS_RENDER_RAW) != 0, params->exposure,
                                   params->palette, valid, s0,
                                   mode == POLVIS_MODE_S1 ? s1 : mode == POLVIS_MODE_S2 ? s2 : s3, c);
    return polvis__k_colour(mode, params->palette, valid, l2, pp, s0, s1, s2, s3, c);
}

/* The overlay (R11) of F and C of the lanes from pixel p, for an output of overlay `overlay` and exposure
 * k: clamp01(polvis__linear(...)) into v[0..2][p], what the encoder takes. */
static POLVIS__INLINE void polvis__k_overlay(uint32_t overlay, double k, const polvis__soa *soa, size_t p,
                                             kvd f, const kvd c[3], double v[3][POLVIS__BLOCK])
{
    kvd o[3], g, h;
    int i;
    switch (overlay) {
    case POLVIS_OVERLAY_NONE:
        for (i = 0; i < 3; i++)
            o[i] = k_mul(f, c[i]);
        break;
    case POLVIS_OVERLAY_DIRECT:
        g = polvis__k_clamp01(k_mul(k_set1(k), k_loadu(soa->v[4] + p)));
        h = k_mul(k_sub(k_set1(1.0), f), g);
        for (i = 0; i < 3; i++)
            o[i] = k_add(k_mul(f, k_mul(f, c[i])), h);
        break;
    default: /* LUMINANCE */
        g = polvis__k_clamp01(k_mul(k_set1(k), k_loadu(soa->v[4] + p)));
        h = k_mul(k_sub(k_set1(1.0), f), g);
        for (i = 0; i < 3; i++)
            o[i] = k_add(k_mul(f, k_mul(g, k_mul(f, c[i]))), h);
        break;
    }
    for (i = 0; i < 3; i++)
        k_storeu(v[i] + p, polvis__k_clamp01(o[i]));
}

/* The clamped linear outputs clamp01(polvis__linear(...)) of n <= POLVIS__BLOCK pixels (every mode but
 * SANITY; the AoLP modes read soa->w, which must hold params->wheel) into v[0..2][p]: what the encoder
 * takes. */
void POLVIS__K(polvis__linear_block)(const polvis_render_params *params, const polvis__soa *soa,
                                     size_t n, double v[3][POLVIS__BLOCK])
{
    size_t p;
    for (p = 0; p < n; p += KW) {
        kvd c[3];
        const kvd f = polvis__k_mode_cf(params, soa, p, c);
        polvis__k_overlay(params->overlay, params->exposure, soa, p, f, c, v);
    }
}

/* The codes (spec R13) of n <= POLVIS__BLOCK values of each of 3 channels, already clamped to [0, 1]
 * and in whole vectors (the lanes after n are encoded, not stored), into rgb[3p + c]. */
static POLVIS__INLINE void polvis__k_encode3(double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb)
{
#if KW == 4
    uint8_t last[12];
    __m256i c[3];
    size_t p, q;
    int i, h;
    for (p = 0; p < n; p += 2 * KW) {
        for (i = 0; i < 3; i++) /* the upper half only where one of its pixels is wanted */
            c[i] = polvis__k_encode8(k_loadu(v[i] + p), n - p > KW ? k_loadu(v[i] + p + KW) : k_zero());
        for (h = 0; h < 2 && (q = p + (size_t)h * KW) < n; h++) {
            const __m128i r = h ? _mm256_extracti128_si256(c[0], 1) : _mm256_castsi256_si128(c[0]);
            const __m128i g = h ? _mm256_extracti128_si256(c[1], 1) : _mm256_castsi256_si128(c[1]);
            const __m128i b = h ? _mm256_extracti128_si256(c[2], 1) : _mm256_castsi256_si128(c[2]);
            if (n - q >= KW) {
                polvis__k_rgb4(r, g, b, rgb + 3 * q);
            } else {
                polvis__k_rgb4(r, g, b, last);
                memcpy(rgb + 3 * q, last, 3 * (n - q));
            }
        }
    }
#else
    polvis__encode_rgb(v, n, rgb);
#endif
}

/* SANITY never comes here: polvis_render.c shades it with the scalar form, which is faster for its
 * flags and grey values. The m <= POLVIS__SAME outputs params[j] into rgb[j] have the same F and C
 * (polvis_simd.h), computed once per vector; each output's overlay and encoding follow. */
void POLVIS__K(polvis__shade_block)(const polvis_render_params *const *params, size_t m,
                                    const polvis__soa *soa, size_t n, uint8_t *const *rgb)
{
    double v[POLVIS__SAME][3][POLVIS__BLOCK];
    size_t p, j;
    for (p = 0; p < n; p += KW) {
        kvd c[3];
        const kvd f = polvis__k_mode_cf(params[0], soa, p, c);
        for (j = 0; j < m; j++)
            polvis__k_overlay(params[j]->overlay, params[j]->exposure, soa, p, f, c, v[j]);
    }
    for (j = 0; j < m; j++)
        polvis__k_encode3(v[j], n, rgb[j]);
}

/* polvis_encode_srgb8 (clamp01, then R13) of k * v[c][p] for n <= POLVIS__BLOCK pixels into
 * rgb[3p + c]: the filter images' encoder (polvis_filter.c). v is overwritten. */
void POLVIS__K(polvis__encode_block)(double k, double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb)
{
    size_t p, m;
    int i;
    for (m = n; m % KW != 0; m++) /* whole vectors: the lanes after n are encoded, not stored */
        v[0][m] = v[1][m] = v[2][m] = 0.0;
    for (p = 0; p < m; p += KW)
        for (i = 0; i < 3; i++)
            k_storeu(v[i] + p, polvis__k_clamp01(k_mul(k_set1(k), k_loadu(v[i] + p))));
    polvis__k_encode3(v, n, rgb);
}

#endif /* POLVIS_KERN_H */
