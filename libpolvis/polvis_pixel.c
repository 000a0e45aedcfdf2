/* polvis_pixel.c - the per-pixel rules, and the single-value calls of polvis.h that expose them.
 *
 * Spec sections: 5 (derived quantities and validity, R9), 6 and 7 (colour constants and the mode
 * colours C and factors F, R10), 17.1 (colour and factor of the Stokes component plots S1..S3, spec
 * 1.1), 8 (the three compositions, R11), 9.4 (grey base g = clamp01(k Y)),
 * 10.3 (sanity output: flags opaque and unscaled, R12; the test itself is polvis_sanity.h) and 11.1
 * (IEC 61966-2-1 encoding and 8-bit quantisation, R13; guard bands in polvis_enc_table.h); spec 1.2:
 * 21.5 (the AoLP wheel modes; the wheel colour is polvis_wheel.c), 22 (the palettes of the plane mode
 * and of s1, s2) and 24.2 (what a pixel under the noise floor shows).
 *
 * Every expression follows the rules' operation order and parenthesisation in binary64, so that an
 * independent implementation agrees to the last bit (compiled with -ffp-contract=off).
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_internal.h"
#include "polvis_enc_table.h"
#include "polvis_sanity.h"
#include "polvis_simd.h"

/* clamp01(NaN) = 0, clamp01(x) = min(max(x, 0), 1) (spec 0.5). */
static inline double polvis__clamp01(double x)
{
    if (!(x > 0.0))
        return 0.0; /* NaN, -Inf, negatives, -0 */
    return x < 1.0 ? x : 1.0;
}

static inline double polvis__min1(double x)
{
    return x < 1.0 ? x : 1.0;
}

/* ---- R13: encoding ------------------------------------------------------------------------------ */

/* The rule as written: floor(255 * E(v) + 0.5) with E(v) = 1.055 * pow(v, 1/2.4) - 0.055, for
 * 0.0031308 < v < 1. */
static uint8_t polvis__encode_pow(double v)
{
    const double e = 1.055 * pow(v, 1.0 / 2.4) - 0.055;
    return (uint8_t)floor(255.0 * e + 0.5);
}

#if POLVIS__ENC_SCAN != 1
#error "polvis_enc_table.h: the bucket scan below assumes at most one row per bucket"
#endif

/* spec R13. The pow branch first looks v up in guard bands (polvis_enc_table.h): outside a band the
 * code is determined whatever the last bits of pow are (the generator states the argument), so pow is
 * called only inside a band, i.e. almost never. The result is the rule's for every double. */
static inline uint8_t polvis__encode(double linear)
{
    const double v = polvis__clamp01(linear);
    uint64_t b;
    unsigned i;
    if (v <= 0.0031308)
        return (uint8_t)floor(255.0 * (12.92 * v) + 0.5);
    memcpy(&b, &v, sizeof b);
    i = polvis__enc_start[(size_t)((b >> 45) - POLVIS__ENC_KEY0)];
    if (i + 1u < POLVIS__ENC_ROWS && polvis__enc_band[i + 1u][0] <= v)
        i++;
    if (v > polvis__enc_band[i][1])
        return (uint8_t)(POLVIS__ENC_FIRST + i);
    return polvis__encode_pow(v);
}

/* polvis__encode after clamp01, without branches on v but the guard-band one (polvis_simd.h): the
 * same table walk, with the linear segment's code computed for every v and selected. For v in
 * [0, 0.0031308], 255 * (12.92 * v) + 0.5 lies in [0.5, 11), so truncation is floor; for larger v
 * (<= 1) it is below 3296 and the value is discarded. */
static POLVIS__INLINE uint8_t polvis__encode_clamped(double v)
{
    /* lin: all ones for the linear segment, else 0; the selections below are bitwise */
    const uint64_t lin = (uint64_t)0 - (uint64_t)(v <= 0.0031308);
    const unsigned lc = (unsigned)(int)(255.0 * (12.92 * v) + 0.5);
    uint64_t b;
    unsigned i, j;
    memcpy(&b, &v, sizeof b);
    /* (b >> 45) - KEY0 wraps for the linear segment, whose key is masked to 0 */
    i = polvis__enc_start[(size_t)(((b >> 45) - POLVIS__ENC_KEY0) & ~lin)];
    j = i + (unsigned)(i < POLVIS__ENC_ROWS - 1u);
    i += (unsigned)(j != i) & (unsigned)(polvis__enc_band[j][0] <= v);
    if (((unsigned)~lin & (unsigned)!(v > polvis__enc_band[i][1])) != 0u)
        return polvis__encode_pow(v); /* inside a guard band: rare */
    return (uint8_t)((lc & (unsigned)lin) | ((POLVIS__ENC_FIRST + i) & (unsigned)~lin));
}

void polvis__encode_rgb(double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb)
{
    size_t p;
    for (p = 0; p < n; p++) {
        rgb[3 * p] = polvis__encode_clamped(v[0][p]);
        rgb[3 * p + 1] = polvis__encode_clamped(v[1][p]);
        rgb[3 * p + 2] = polvis__encode_clamped(v[2][p]);
    }
}

void polvis__soa_load(const double *reduced, size_t n, polvis__soa *soa)
{
    size_t p;
    for (p = 0; p < n; p++) {
        const double *r = reduced + p * POLVIS_REDUCED_STRIDE;
        soa->v[0][p] = r[0];
        soa->v[1][p] = r[1];
        soa->v[2][p] = r[2];
        soa->v[3][p] = r[3];
        soa->v[4][p] = r[4];
    }
    for (; p < POLVIS__BLOCK; p++)
        soa->v[0][p] = soa->v[1][p] = soa->v[2][p] = soa->v[3][p] = soa->v[4][p] = 0.0;
    soa->wheel = POLVIS__NO_WHEEL;
}

void polvis__soa_wheel(polvis__soa *soa, uint32_t wheel, size_t n)
{
    size_t p;
    if (soa->wheel == wheel)
        return;
    for (p = 0; p < n; p++) {
        double c[3];
        polvis__wheel_colour(wheel, soa->v[1][p], soa->v[2][p], c);
        soa->w[0][p] = c[0];
        soa->w[1][p] = c[1];
        soa->w[2][p] = c[2];
    }
    for (; p < POLVIS__BLOCK; p++)
        soa->w[0][p] = soa->w[1][p] = soa->w[2][p] = 0.0;
    soa->wheel = wheel;
}

uint8_t polvis_encode_srgb8(double linear)
{
    return polvis__encode(linear);
}

/* ---- R9: derived quantities ---------------------------------------------------------------------- */

typedef struct polvis__dq {
    double dop, dolp, docp, rl, rc, p, l;
    int valid;
} polvis__dq;

/* spec 5.1: a pixel is valid when S0..S3 are finite, S0 > 0 and P = sqrt(S1^2 + S2^2 + S3^2) is
 * finite (squares of doubles above ~1.34e154 overflow). */
static inline int polvis__valid(const double s[4], double p)
{
    return isfinite(s[0]) && isfinite(s[1]) && isfinite(s[2]) && isfinite(s[3]) && s[0] > 0.0
           && isfinite(p);
}

static inline void polvis__derive(const double s[4], polvis__dq *q)
{
    const double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
    const double l2 = s1 * s1 + s2 * s2;
    q->p = sqrt(l2 + s3 * s3);
    q->l = sqrt(l2);
    q->valid = polvis__valid(s, q->p);
    if (q->valid) {
        q->dop = q->p / s0;
        q->dolp = q->l / s0;
        q->docp = fabs(s3) / s0;
    } else {
        q->dop = q->dolp = q->docp = 0.0;
    }
    if (q->valid && q->p > 0.0) {
        q->rl = q->l / q->p;
        q->rc = fabs(s3) / q->p;
    } else {
        q->rl = q->rc = 0.0;
    }
}

polvis_result polvis_derive(const double stokes[4], polvis_derived *out)
{
    polvis__dq q;
    polvis_derived full;
    if (stokes == NULL || out == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (!polvis__size_ok(out->size, POLVIS_DERIVED_V1_SIZE, sizeof full))
        return POLVIS_ERR_BAD_PARAM;
    polvis__derive(stokes, &q);
    memset(&full, 0, sizeof full);
    full.size = out->size;
    full.dop = q.dop;
    full.dolp = q.dolp;
    full.docp = q.docp;
    full.rdop_l = q.rl;
    full.rdop_c = q.rc;
    full.p = q.p;
    full.l = q.l;
    full.valid = q.valid;
    full.reserved = 0;
    memcpy(out, &full, out->size); /* the caller's fields only (see polvis.h "Sized structs") */
    return POLVIS_OK;
}

/* ---- R10, spec 17 / R12: colour C and factor F ------------------------------------------------- */

/* Spec 22.1: K1+, K1-, K2+, K2- of each palette (linear light). With the standard one, (22.1) is (7.3)
 * to the bit: every product is u * 1 = u or u * 0 = +0. */
const double polvis__palette_k[2][4][3] = {
    { { 0.0, 1.0, 0.0 }, { 1.0, 0.0, 0.0 }, { 1.0, 1.0, 0.0 }, { 0.0, 0.0, 1.0 } },
    { { 0.0, 0.0, 1.0 }, { 1.0, 1.0, 0.0 }, { 0.0, 1.0, 1.0 }, { 0.25, 0.25, 1.0 } }
};

/* Mode 1-4 (mode already checked). Each mode computes only the quantities it needs, each with exactly
 * the expression of polvis__derive (spec R9), so the values are the same. */
static inline double polvis__colour(uint32_t mode, uint32_t palette, const double s[4], double c[3])
{
    const double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
    const double l2 = s1 * s1 + s2 * s2;
    const double p = sqrt(l2 + s3 * s3);
    c[0] = c[1] = c[2] = 0.0;
    if (!polvis__valid(s, p))
        return 0.0; /* DOP = DoLP = DoCP = 0, C = 0 */
    switch (mode) {
    case POLVIS_MODE_DOP:
        c[0] = 1.0;
        return polvis__min1(p / s0);
    case POLVIS_MODE_TOP: {
        if (p > 0.0) {
            /* clamp(rL * cyan + rC * yellow) = (rC, min(1, rL + rC), rL) */
            const double rl = sqrt(l2) / p, rc = fabs(s3) / p;
            c[0] = polvis__clamp01(rc);
            c[1] = polvis__clamp01(rl + rc);
            c[2] = polvis__clamp01(rl);
        }
        return polvis__min1(p / s0);
    }
    case POLVIS_MODE_PLANE: {
        const double l = sqrt(l2);
        if (l > 0.0) { /* (22.1) */
            const double u = fabs(s1) / l, v = fabs(s2) / l;
            const double(*k)[3] = polvis__palette_k[palette];
            int i;
            for (i = 0; i < 3; i++)
                c[i] = polvis__clamp01((s1 > 0.0 ? u * k[0][i] : s1 < 0.0 ? u * k[1][i] : 0.0)
                                       + (s2 > 0.0 ? v * k[2][i] : s2 < 0.0 ? v * k[3][i] : 0.0));
        }
        return polvis__min1(l / s0);
    }
    default: /* POLVIS_MODE_CHIRALITY */
        if (s3 > 0.0) {
            c[2] = 1.0;
        } else if (s3 < 0.0) {
            c[0] = 1.0;
            c[1] = 1.0;
        }
        return polvis__min1(fabs(s3) / s0);
    }
}

/* Spec 17.1: colour C and factor F of the Stokes component plot `mode` (POLVIS_MODE_S1..S3), mode
 * already checked; raw != 0: v = k * Sj, else Sj / S0; S1 and S2 in the palette's colours (22.2). */
static inline double polvis__component_colour(uint32_t mode, int raw, double k, uint32_t palette,
                                              const double s[4], double c[3])
{
    const double s0 = s[0], s1 = s[1], s2 = s[2], s3 = s[3];
    const double p = sqrt((s1 * s1 + s2 * s2) + s3 * s3);
    double v, f;
    const int j = (int)(mode - POLVIS_MODE_S1) + 1; /* component 1..3 */
    c[0] = c[1] = c[2] = 0.0;
    /* (17.1): invalid pixels (5.1) show nothing, in both forms. */
    if (!polvis__valid(s, p))
        return 0.0;
    v = raw ? k * s[j] : s[j] / s0;
    if (!(v > 0.0) && !(v < 0.0))
        return 0.0;
    /* (17.2) colours: S1 K1+ / K1-, S2 K2+ / K2- of the palette (standard: green / red, yellow / blue);
     * S3 + blue, - yellow. */
    if (j < 3) {
        const double *kc = polvis__palette_k[palette][2 * (j - 1) + (v > 0.0 ? 0 : 1)];
        c[0] = kc[0];
        c[1] = kc[1];
        c[2] = kc[2];
    } else if (v < 0.0) {
        c[0] = 1.0;
        c[1] = 1.0;
    } else {
        c[2] = 1.0;
    }
    f = fabs(v);
    return f < 1.0 ? f : 1.0;
}

/* Spec 21.5: colour C = W of the wheel and factor F of the modes AOLP (F = 1) and AOLP_DOLP
 * (F = min(DoLP, 1)) for a valid pixel with L > 0; else C = 0, F = 0. */
static inline double polvis__aolp_colour(uint32_t mode, uint32_t wheel, const double s[4], double c[3])
{
    const double l2 = s[1] * s[1] + s[2] * s[2];
    const double p = sqrt(l2 + s[3] * s[3]), l = sqrt(l2);
    c[0] = c[1] = c[2] = 0.0;
    if (!polvis__valid(s, p) || !(l > 0.0))
        return 0.0;
    polvis__wheel_colour(wheel, s[1], s[2], c);
    return mode == POLVIS_MODE_AOLP ? 1.0 : polvis__min1(l / s[0]);
}

/* C and F of every mode but SANITY (params checked). */
static inline double polvis__mode_cf(const polvis_render_params *p, const double s[4], double c[3])
{
    if (p->mode >= POLVIS_MODE_AOLP) /* spec 21 */
        return polvis__aolp_colour(p->mode, p->wheel, s, c);
    if (p->mode >= POLVIS_MODE_S1) /* spec 17 */
        return polvis__component_colour(p->mode, (p->flags & POLVIS_RENDER_RAW) != 0, p->exposure,
                                        p->palette, s, c);
    return polvis__colour(p->mode, p->palette, s, c);
}

polvis_result polvis_mode_colour(polvis_mode mode, const double stokes[4], polvis_cause cause,
                                 double colour[3], double *factor)
{
    if (stokes == NULL || colour == NULL || factor == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (mode < POLVIS_MODE_DOP || mode > POLVIS_MODE_AOLP_DOLP)
        return POLVIS_ERR_BAD_PARAM;
    if (mode >= POLVIS_MODE_AOLP) { /* spec 21, default wheel */
        *factor = polvis__aolp_colour(mode, POLVIS_WHEEL_CYCLIC, stokes, colour);
        return POLVIS_OK;
    }
    if (mode >= POLVIS_MODE_S1) { /* spec 17, normalised form */
        *factor = polvis__component_colour(mode, 0, 1.0, POLVIS_PALETTE_STANDARD, stokes, colour);
        return POLVIS_OK;
    }
    if (mode == POLVIS_MODE_SANITY) {
        if (cause > POLVIS_SANITY_DARK)
            return POLVIS_ERR_BAD_PARAM;
        polvis__flag_colour(cause, colour);
        *factor = cause != POLVIS_SANITY_CLEAN ? 1.0 : 0.0;
        return POLVIS_OK;
    }
    *factor = polvis__colour(mode, POLVIS_PALETTE_STANDARD, stokes, colour);
    return POLVIS_OK;
}

polvis_cause polvis_sanity_cause(const double stokes[4])
{
    if (stokes == NULL)
        return POLVIS_SANITY_CLEAN;
    return polvis__cause(stokes[0], stokes[1], stokes[2], stokes[3]);
}

/* ---- R11 / R12: compositions ------------------------------------------------------------------------ */

polvis_result polvis__render_params_get(const polvis_render_params *in, polvis_render_params *out)
{
    const polvis_render_params *p = out;
    if (in == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (polvis__render_params_load(in, out) != POLVIS_OK || p->mode < POLVIS_MODE_DOP
        || p->mode > POLVIS_MODE_AOLP_DOLP || p->overlay > POLVIS_OVERLAY_LUMINANCE
        || p->reserved != 0 || !isfinite(p->exposure) || !(p->exposure > 0.0)
        || (p->flags & ~(uint32_t)POLVIS_RENDER_RAW) != 0 || p->reserved2 != 0
        || p->wheel > POLVIS_WHEEL_HSV || p->palette > POLVIS_PALETTE_CB || !isfinite(p->min_s0)
        || !(p->min_s0 >= 0.0))
        return POLVIS_ERR_BAD_PARAM;
    return POLVIS_OK;
}

polvis_result polvis_render_params_check(const polvis_render_params *params)
{
    polvis_render_params full;
    return polvis__render_params_get(params, &full);
}

/* Linear output of one pixel; params and cause (<= DARK) already checked. */
static inline void polvis__linear(const polvis_render_params *p, const double s[4], double y,
                                  uint32_t cause, double out[3])
{
    const uint32_t overlay = p->overlay;
    const double k = p->exposure;
    double c[3], f, g;
    int i;
    if (p->mode == POLVIS_MODE_SANITY) {
        /* R12: flags opaque and unscaled (DARK too, 24.2); clean = black (none) or g (both overlays). */
        cause = polvis__dark(cause, s[0], p->min_s0);
        if (cause != POLVIS_SANITY_CLEAN) {
            polvis__flag_colour(cause, out);
        } else {
            g = overlay == POLVIS_OVERLAY_NONE ? 0.0 : polvis__clamp01(k * y);
            out[0] = out[1] = out[2] = g;
        }
        return;
    }
    if (s[0] < p->min_s0) { /* 24.2: under the floor no polarisation (an invalid pixel is drawn so too) */
        c[0] = c[1] = c[2] = 0.0;
        f = 0.0;
    } else {
        f = polvis__mode_cf(p, s, c);
    }
    switch (overlay) {
    case POLVIS_OVERLAY_NONE:
        for (i = 0; i < 3; i++)
            out[i] = f * c[i];
        break;
    case POLVIS_OVERLAY_DIRECT:
        g = polvis__clamp01(k * y);
        for (i = 0; i < 3; i++)
            out[i] = f * (f * c[i]) + (1.0 - f) * g;
        break;
    default: /* LUMINANCE */
        g = polvis__clamp01(k * y);
        for (i = 0; i < 3; i++)
            out[i] = f * (g * (f * c[i])) + (1.0 - f) * g;
        break;
    }
}

polvis_result polvis_shade_linear(const polvis_render_params *in, const double stokes[4],
                                  double luminance, polvis_cause cause, double linear[3])
{
    polvis_render_params full;
    const polvis_render_params *params = &full;
    polvis_result rc;
    if (in == NULL || stokes == NULL || linear == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__render_params_get(in, &full);
    if (rc != POLVIS_OK)
        return rc;
    if (params->mode == POLVIS_MODE_SANITY && cause > POLVIS_SANITY_DARK)
        return POLVIS_ERR_BAD_PARAM;
    polvis__linear(params, stokes, luminance, cause, linear);
    return POLVIS_OK;
}

void polvis__shade_run(const polvis_render_params *params, const double *reduced,
                       const uint8_t *causes, size_t n, uint8_t *rgb)
{
    size_t p;
    for (p = 0; p < n; p++) {
        const double *r = reduced + p * POLVIS_REDUCED_STRIDE;
        double out[3];
        polvis__linear(params, r, r[4], causes != NULL ? causes[p] : 0u, out);
        rgb[3 * p] = polvis__encode(out[0]);
        /* Grey and repeated channels are common: encode each distinct value once. */
        rgb[3 * p + 1] = out[1] == out[0] ? rgb[3 * p] : polvis__encode(out[1]);
        rgb[3 * p + 2] = out[2] == out[0] ? rgb[3 * p]
                       : out[2] == out[1] ? rgb[3 * p + 1] : polvis__encode(out[2]);
    }
}
