/* polvis_filter.c - spec 1.1 additions: the polariser simulation and the intensity image (spec 16), and
 * the intensity maps Imax, Imin, diffuse and specular of spec 1.2 (23.1), shown the same way.
 * The colour of the Stokes component plots (spec 17) is a mode colour, in polvis_pixel.c.
 *
 * Spec sections: 16.1-16.2 (transmitted intensity of an ideal linear or circular filter), 16.3 (no
 * filter: the intensity image), 16.4-16.5 (per-channel display: RGB per channel, XYZ through the
 * IEC 61966-2-1 matrix, MONO/SPECTRAL/GENERIC grey with the grey weights of 9.1). Every expression
 * is in the written order, binary64, no FMA.
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_internal.h"
#include "polvis_reduce.h"
#include "polvis_simd.h"

/* ---- Spec 16: polariser simulation and intensity ------------------------------------------------ */

static void polvis__filter_defaults(polvis_filter_params *p)
{
    memset(p, 0, sizeof *p);
    p->size = (uint32_t)sizeof *p;
    p->filter = POLVIS_FILTER_NONE;
    p->angle_deg = 0.0;
    p->exposure = 1.0;
}

polvis_result polvis_filter_params_init_size(polvis_filter_params *params, size_t size)
{
    polvis_filter_params def;
    if (params == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (size < POLVIS_FILTER_PARAMS_V1_SIZE || size > sizeof def)
        return POLVIS_ERR_BAD_PARAM;
    polvis__filter_defaults(&def);
    memcpy(params, &def, size);
    params->size = (uint32_t)size;
    return POLVIS_OK;
}

/* The filter's coefficients: I = a0*S0 + a1*S1 + a2*S2 + a3*S3 is NOT how it is evaluated (the
 * written order of 16.1-16.2 is); c2 and s2 are cos 2theta and sin 2theta of (16.1). */
typedef struct polvis__filt {
    uint32_t filter;
    double c2, s2;
    double k;
} polvis__filt;

static polvis_result polvis__filter_get(const polvis_filter_params *in, polvis__filt *f)
{
    polvis_filter_params p;
    double t;
    if (in == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    polvis__filter_defaults(&p);
    if (!polvis__size_ok(in->size, POLVIS_FILTER_PARAMS_V1_SIZE, sizeof p))
        return POLVIS_ERR_BAD_PARAM;
    memcpy(&p, in, in->size);
    if (p.filter > POLVIS_FILTER_SPECULAR || !isfinite(p.angle_deg) || !isfinite(p.exposure)
        || !(p.exposure > 0.0))
        return POLVIS_ERR_BAD_PARAM;
    f->filter = p.filter;
    f->k = p.exposure;
    /* (16.1a): theta' = theta modulo 180 in [0, 180); multiples of 45 exact. */
    t = fmod(p.angle_deg, 180.0);
    if (t < 0.0)
        t += 180.0;
    if (t >= 180.0)
        t = 0.0;
    if (t == 0.0) {
        f->c2 = 1.0;
        f->s2 = 0.0;
    } else if (t == 45.0) {
        f->c2 = 0.0;
        f->s2 = 1.0;
    } else if (t == 90.0) {
        f->c2 = -1.0;
        f->s2 = 0.0;
    } else if (t == 135.0) {
        f->c2 = 0.0;
        f->s2 = -1.0;
    } else {
        const double r = t * (3.141592653589793 / 90.0);
        f->c2 = cos(r);
        f->s2 = sin(r);
    }
    return POLVIS_OK;
}

static inline double polvis__transmit(const polvis__filt *f, double s0, double s1, double s2, double s3)
{
    switch (f->filter) {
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

polvis_result polvis_filter_intensity(const polvis_filter_params *params, const double stokes[4],
                                      double *intensity)
{
    polvis__filt f;
    polvis_result rc;
    if (params == NULL || stokes == NULL || intensity == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__filter_get(params, &f);
    if (rc != POLVIS_OK)
        return rc;
    *intensity = polvis__transmit(&f, stokes[0], stokes[1], stokes[2], stokes[3]);
    return POLVIS_OK;
}


/* polvis_render's checks: used planes valid, offsets within ptrdiff_t, rgb rows not overlapping. */
static int polvis__filter_args_ok(const polvis_layout *lay, const polvis_plane *planes,
                                  size_t plane_count, uint32_t width, uint32_t rows,
                                  const uint8_t *rgb8, ptrdiff_t rgb_stride)
{
    return polvis__check_planes(lay, planes, plane_count, width, rows) == POLVIS_OK
        && polvis__rgb_ok(rgb8, rgb_stride, width, rows);
}

/* (16.5) IEC 61966-2-1 XYZ -> linear sRGB. */
static const double polvis__xyz_rgb[3][3] = {
    { 3.2406, -1.5372, -0.4986 },
    { -0.9689, 1.8758, 0.0415 },
    { 0.0557, -0.2040, 1.0570 }
};

/* Cell width Delta_i of spectral channel i (spec 4.4). */
static double polvis__delta(const polvis_layout *lay, uint32_t i)
{
    const double *l = lay->lambda_nm;
    const uint32_t n = lay->n;
    if (n == 1)
        return 1.0;
    if (i == 0)
        return l[1] - l[0];
    if (i == n - 1)
        return l[n - 1] - l[n - 2];
    return (l[i + 1] - l[i - 1]) / 2.0;
}

/* The components (bit k = S_k) that the filter's formula reads (polvis__transmit). */
static unsigned polvis__needs(uint32_t filter)
{
    switch (filter) {
    case POLVIS_FILTER_NONE: return 1u;
    case POLVIS_FILTER_CIRCULAR_RIGHT:
    case POLVIS_FILTER_CIRCULAR_LEFT: return 9u;
    default: return 7u; /* LINEAR, IMAX, IMIN, DIFFUSE, SPECULAR */
    }
}

/* The filtered intensity of channel i (16.1-16.3, 23.1) of the n <= POLVIS__BLOCK pixels of row y from
 * column x0 into t: the components read with the handedness sign (spec 2.5), an absent one 0; each
 * pixel's operations those of polvis__transmit, in its order. */
static void polvis__channel_block(const polvis_layout *lay, const polvis__filt *f,
                                  const polvis_plane *planes, uint32_t i, uint32_t x0, uint32_t y,
                                  size_t n, double *t)
{
    double comp[4][POLVIS__BLOCK];
    const unsigned need = polvis__needs(f->filter);
    size_t p;
    uint32_t k;
    for (k = 0; k < 4; k++) {
        const int32_t idx = lay->index[(size_t)k * lay->n + i];
        if ((need & (1u << k)) == 0u)
            continue;
        if (idx < 0) {
            for (p = 0; p < n; p++)
                comp[k][p] = 0.0;
        } else {
            polvis__load(&planes[idx], x0, y, n, comp[k]);
        }
    }
    if ((need & 8u) != 0u && lay->handedness < 0 && lay->index[(size_t)3 * lay->n + i] >= 0)
        for (p = 0; p < n; p++)
            comp[3][p] = -comp[3][p];
    for (p = 0; p < n; p++)
        t[p] = polvis__transmit(f, comp[0][p], need & 2u ? comp[1][p] : 0.0, need & 2u ? comp[2][p] : 0.0,
                                need & 8u ? comp[3][p] : 0.0);
}

/* Codes of n pixels of linear RGB v (f->k * v, clamp01 inside the encoder, spec 11.1) into out, with
 * the kernel form of the batch calls (polvis_simd.h). */
static void polvis__filter_encode(const polvis__filt *f, double v[3][POLVIS__BLOCK], size_t n, uint8_t *out)
{
    polvis__encode_block_isa(polvis__isa(), f->k, v, n, out);
}

/* (16.6) the spectral colour of n pixels of row y from x0 (ysum != 0: a channel lies in 360..830 nm).
 * Zero weights are omitted (spec 4.5); the sums run over the channels in order. */
static void polvis__spectral_block(const polvis_layout *lay, const polvis__filt *f,
                                   const polvis_plane *planes, double ysum, uint32_t x0, uint32_t y,
                                   size_t n, uint8_t *out)
{
    double xyz[3][POLVIS__BLOCK], v[3][POLVIS__BLOCK], t[POLVIS__BLOCK];
    int started[3] = { 0, 0, 0 };
    uint32_t i;
    size_t p;
    int m;
    for (m = 0; m < 3; m++)
        for (p = 0; p < n; p++)
            xyz[m][p] = 0.0;
    for (i = 0; i < lay->n; i++) {
        const double l = lay->lambda_nm[i], d = polvis__delta(lay, i);
        double w[3];
        w[0] = polvis__cie_xbar(l) * d;
        w[1] = polvis_cie_ybar(l) * d;
        w[2] = polvis__cie_zbar(l) * d;
        if (w[0] == 0.0 && w[1] == 0.0 && w[2] == 0.0)
            continue;
        polvis__channel_block(lay, f, planes, i, x0, y, n, t);
        for (m = 0; m < 3; m++) {
            if (w[m] == 0.0)
                continue;
            for (p = 0; p < n; p++)
                xyz[m][p] = started[m] ? xyz[m][p] + w[m] * t[p] : w[m] * t[p];
            started[m] = 1;
        }
    }
    for (p = 0; p < n; p++) {
        for (m = 0; m < 3; m++)
            xyz[m][p] = xyz[m][p] / ysum;
        for (m = 0; m < 3; m++)
            v[m][p] = (polvis__xyz_rgb[m][0] * xyz[0][p] + polvis__xyz_rgb[m][1] * xyz[1][p])
                      + polvis__xyz_rgb[m][2] * xyz[2][p];
    }
    polvis__filter_encode(f, v, n, out);
}

/* (16.4) n pixels of row y from x0 of any other layout: RGB per channel, XYZ through the matrix of
 * (16.5), else the grey sum of c_i * I_i over the non-zero c_i, left to right (16.4c; spec 4.5 "Zero
 * weights"), over sum c. */
static void polvis__display_block(const polvis_layout *lay, const polvis__filt *f,
                                  const polvis_plane *planes, uint32_t x0, uint32_t y, size_t n,
                                  uint8_t *out)
{
    const int colour = lay->kind == POLVIS_LAYOUT_RGB || lay->kind == POLVIS_LAYOUT_XYZ;
    double ich[3][POLVIS__BLOCK], v[3][POLVIS__BLOCK], t[POLVIS__BLOCK], gsum[POLVIS__BLOCK];
    int first = 1;
    uint32_t i;
    size_t p;
    int m;
    for (p = 0; p < n; p++)
        gsum[p] = 0.0;
    for (i = 0; i < lay->n; i++) {
        if (!colour && lay->c[i] == 0.0)
            continue;
        polvis__channel_block(lay, f, planes, i, x0, y, n, colour ? ich[i] : t); /* RGB, XYZ: n = 3 */
        if (colour)
            continue;
        for (p = 0; p < n; p++) {
            const double term = lay->c[i] * t[p];
            gsum[p] = first ? term : gsum[p] + term;
        }
        first = 0;
    }
    for (p = 0; p < n; p++) {
        if (lay->kind == POLVIS_LAYOUT_RGB) {
            for (m = 0; m < 3; m++)
                v[m][p] = ich[m][p];
        } else if (lay->kind == POLVIS_LAYOUT_XYZ) {
            for (m = 0; m < 3; m++)
                v[m][p] = (polvis__xyz_rgb[m][0] * ich[0][p] + polvis__xyz_rgb[m][1] * ich[1][p])
                          + polvis__xyz_rgb[m][2] * ich[2][p];
        } else {
            v[0][p] = v[1][p] = v[2][p] = gsum[p] / lay->c_sum;
        }
    }
    polvis__filter_encode(f, v, n, out);
}

/* Rows are done in blocks of POLVIS__BLOCK pixels, each sample read once (polvis_reduce.h's loader). */
polvis_result polvis_filter_render(const polvis_layout *lay, const polvis_filter_params *params,
                                   const polvis_plane *planes, size_t plane_count, uint32_t width,
                                   uint32_t rows, uint8_t *rgb8, ptrdiff_t rgb_stride)
{
    polvis__filt f;
    polvis_result rc;
    double ysum = 0.0;
    uint32_t x, y, i;
    if (params == NULL || !polvis__filter_args_ok(lay, planes, plane_count, width, rows, rgb8, rgb_stride))
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__filter_get(params, &f);
    if (rc != POLVIS_OK)
        return rc;
    if (lay->kind == POLVIS_LAYOUT_SPECTRAL) /* (16.6), unless no channel lies in 360..830 nm (16.4) */
        for (i = 0; i < lay->n; i++)
            ysum += polvis_cie_ybar(lay->lambda_nm[i]) * polvis__delta(lay, i);
    for (y = 0; y < rows; y++) {
        uint8_t *out = rgb8 + (ptrdiff_t)y * rgb_stride;
        for (x = 0; x < width; x += POLVIS__BLOCK) {
            const size_t n = width - x < POLVIS__BLOCK ? width - x : POLVIS__BLOCK;
            if (lay->kind == POLVIS_LAYOUT_SPECTRAL && ysum != 0.0)
                polvis__spectral_block(lay, &f, planes, ysum, x, y, n, out + (size_t)3 * x);
            else
                polvis__display_block(lay, &f, planes, x, y, n, out + (size_t)3 * x);
        }
    }
    return POLVIS_OK;
}
