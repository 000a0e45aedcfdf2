/* polvis_filter.c - spec 1.1 additions: the polariser simulation and the intensity image (spec 16), and
 * the intensity maps Imax, Imin, diffuse and specular of spec 1.2 (23.1), shown the same way.
 * The colour of the Stokes component plots (spec 17) is a mode colour, in polvis_pixel.c.
 *
 * Spec sections: 16.1-16.2 (transmitted intensity of an ideal linear or circular filter), 16.3 (no
 * filter: the intensity image), 16.4-16.5 (per-channel display: RGB per channel, XYZ through the
 * IEC 61966-2-1 matrix, MONO/SPECTRAL/GENERIC grey with the grey weights of 9.1). Every expression
 * is in the written order, binary64, no FMA. The per-channel intensities of a block come from the
 * kernel form of polvis_simd.h: the scalar form here, one loop per formula of polvis_filtkern.h's rule,
 * or the vector form of polvis_filtkern.h (polvis_kern_sse2.c, polvis_kern_avx2.c).
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_internal.h"
#include "polvis_filtkern.h"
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
    *intensity = polvis__transmit_of(f.filter, &f, stokes[0], stokes[1], stokes[2], stokes[3]);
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

/* The scalar form of the filtered intensity of channel i (16.1-16.3, 23.1) of n <= POLVIS__BLOCK pixels
 * of row y from x0 into t: polvis_filtkern.h's load and rule, one loop per formula. */
static void polvis__channel_scalar(const polvis_layout *lay, const polvis__filt *f,
                                   const polvis_plane *planes, uint32_t i, uint32_t x0, uint32_t y,
                                   size_t n, double *t)
{
    double b[4][POLVIS__BLOCK];
    const double(*cb)[POLVIS__BLOCK] = (const double(*)[POLVIS__BLOCK])b;
    polvis__filter_load(lay, f->filter, planes, i, x0, y, n, b);
    switch (f->filter) { /* a constant filter each: no test per pixel */
    case POLVIS_FILTER_LINEAR: polvis__transmit_run(POLVIS_FILTER_LINEAR, f, cb, 0, n, t); break;
    case POLVIS_FILTER_CIRCULAR_RIGHT:
        polvis__transmit_run(POLVIS_FILTER_CIRCULAR_RIGHT, f, cb, 0, n, t);
        break;
    case POLVIS_FILTER_CIRCULAR_LEFT:
        polvis__transmit_run(POLVIS_FILTER_CIRCULAR_LEFT, f, cb, 0, n, t);
        break;
    case POLVIS_FILTER_IMAX: polvis__transmit_run(POLVIS_FILTER_IMAX, f, cb, 0, n, t); break;
    case POLVIS_FILTER_IMIN:
    case POLVIS_FILTER_DIFFUSE: polvis__transmit_run(POLVIS_FILTER_IMIN, f, cb, 0, n, t); break;
    case POLVIS_FILTER_SPECULAR: polvis__transmit_run(POLVIS_FILTER_SPECULAR, f, cb, 0, n, t); break;
    default: polvis__transmit_run(POLVIS_FILTER_NONE, f, cb, 0, n, t); break;
    }
}

/* The filtered intensity of channel i of n <= POLVIS__BLOCK pixels of row y from column x0 into t, with
 * the kernel form isa (polvis_simd.h): the components read with the handedness sign (spec 2.5), an
 * absent one 0; each pixel's operations those of polvis__transmit_of, in its order. */
static void polvis__channel_block(int isa, const polvis_layout *lay, const polvis__filt *f,
                                  const polvis_plane *planes, uint32_t i, uint32_t x0, uint32_t y,
                                  size_t n, double *t)
{
#if POLVIS__HAVE_X86 && defined(__SSE2__)
    if (isa == POLVIS__ISA_AVX2) {
        polvis__filter_channel_avx2(lay, f, planes, i, x0, y, n, t);
        return;
    }
    if (isa == POLVIS__ISA_SSE2) {
        polvis__filter_channel_sse2(lay, f, planes, i, x0, y, n, t);
        return;
    }
#endif
    (void)isa;
    polvis__channel_scalar(lay, f, planes, i, x0, y, n, t);
}

/* Codes of n pixels of linear RGB v (f->k * v, clamp01 inside the encoder, spec 11.1) into out, with
 * the kernel form of the batch calls (polvis_simd.h). */
static void polvis__filter_encode(int isa, const polvis__filt *f, double v[3][POLVIS__BLOCK], size_t n,
                                  uint8_t *out)
{
    polvis__encode_block_isa(isa, f->k, v, n, out);
}

/* (16.6) the spectral colour of n pixels of row y from x0 (ysum != 0: a channel lies in 360..830 nm).
 * Zero weights are omitted (spec 4.5); the sums run over the channels in order (a sum without a term
 * is 0). */
static void polvis__spectral_block(int isa, const polvis_layout *lay, const polvis__filt *f,
                                   const polvis_plane *planes, double ysum, uint32_t x0, uint32_t y,
                                   size_t n, uint8_t *out)
{
    double xyz[3][POLVIS__BLOCK], v[3][POLVIS__BLOCK], t[POLVIS__BLOCK];
    int started[3] = { 0, 0, 0 };
    uint32_t i;
    size_t p;
    int m;
    for (i = 0; i < lay->n; i++) {
        const double l = lay->lambda_nm[i], d = polvis__delta(lay, i);
        double w[3];
        w[0] = polvis__cie_xbar(l) * d;
        w[1] = polvis_cie_ybar(l) * d;
        w[2] = polvis__cie_zbar(l) * d;
        if (w[0] == 0.0 && w[1] == 0.0 && w[2] == 0.0)
            continue;
        polvis__channel_block(isa, lay, f, planes, i, x0, y, n, t);
        for (m = 0; m < 3; m++) {
            const double wm = w[m];
            double *a = xyz[m];
            if (wm == 0.0)
                continue;
            if (started[m])
                for (p = 0; p < n; p++)
                    a[p] = a[p] + wm * t[p];
            else
                for (p = 0; p < n; p++)
                    a[p] = wm * t[p];
            started[m] = 1;
        }
    }
    for (m = 0; m < 3; m++)
        if (!started[m])
            for (p = 0; p < n; p++)
                xyz[m][p] = 0.0;
    for (p = 0; p < n; p++) {
        for (m = 0; m < 3; m++)
            xyz[m][p] = xyz[m][p] / ysum;
        for (m = 0; m < 3; m++)
            v[m][p] = (polvis__xyz_rgb[m][0] * xyz[0][p] + polvis__xyz_rgb[m][1] * xyz[1][p])
                      + polvis__xyz_rgb[m][2] * xyz[2][p];
    }
    polvis__filter_encode(isa, f, v, n, out);
}

/* (16.4) n pixels of row y from x0 of any other layout: RGB per channel (straight into the encoder's
 * input), XYZ through the matrix of (16.5), else the grey sum of c_i * I_i over the non-zero c_i, left
 * to right (16.4c; spec 4.5 "Zero weights"; no term: 0), over sum c. */
static void polvis__display_block(int isa, const polvis_layout *lay, const polvis__filt *f,
                                  const polvis_plane *planes, uint32_t x0, uint32_t y, size_t n,
                                  uint8_t *out)
{
    double ich[3][POLVIS__BLOCK], v[3][POLVIS__BLOCK], t[POLVIS__BLOCK];
    int first = 1;
    uint32_t i;
    size_t p;
    int m;
    if (lay->kind == POLVIS_LAYOUT_RGB || lay->kind == POLVIS_LAYOUT_XYZ) { /* n = 3 channels */
        double(*dst)[POLVIS__BLOCK] = lay->kind == POLVIS_LAYOUT_RGB ? v : ich;
        for (i = 0; i < 3; i++)
            polvis__channel_block(isa, lay, f, planes, i, x0, y, n, dst[i]);
        if (lay->kind == POLVIS_LAYOUT_XYZ)
            for (p = 0; p < n; p++)
                for (m = 0; m < 3; m++)
                    v[m][p] = (polvis__xyz_rgb[m][0] * ich[0][p] + polvis__xyz_rgb[m][1] * ich[1][p])
                              + polvis__xyz_rgb[m][2] * ich[2][p];
        polvis__filter_encode(isa, f, v, n, out);
        return;
    }
    for (i = 0; i < lay->n; i++) { /* the grey sum, in v[0] */
        const double ci = lay->c[i];
        if (ci == 0.0)
            continue;
        polvis__channel_block(isa, lay, f, planes, i, x0, y, n, t);
        if (first)
            for (p = 0; p < n; p++)
                v[0][p] = ci * t[p];
        else
            for (p = 0; p < n; p++)
                v[0][p] = v[0][p] + ci * t[p];
        first = 0;
    }
    for (p = 0; p < n; p++)
        v[0][p] = v[1][p] = v[2][p] = (first ? 0.0 : v[0][p]) / lay->c_sum;
    polvis__filter_encode(isa, f, v, n, out);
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
    int isa;
    if (params == NULL || !polvis__filter_args_ok(lay, planes, plane_count, width, rows, rgb8, rgb_stride))
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__filter_get(params, &f);
    if (rc != POLVIS_OK)
        return rc;
    isa = polvis__isa();
    if (lay->kind == POLVIS_LAYOUT_SPECTRAL) /* (16.6), unless no channel lies in 360..830 nm (16.4) */
        for (i = 0; i < lay->n; i++)
            ysum += polvis_cie_ybar(lay->lambda_nm[i]) * polvis__delta(lay, i);
    for (y = 0; y < rows; y++) {
        uint8_t *out = rgb8 + (ptrdiff_t)y * rgb_stride;
        for (x = 0; x < width; x += POLVIS__BLOCK) {
            const size_t n = width - x < POLVIS__BLOCK ? width - x : POLVIS__BLOCK;
            if (lay->kind == POLVIS_LAYOUT_SPECTRAL && ysum != 0.0)
                polvis__spectral_block(isa, lay, &f, planes, ysum, x, y, n, out + (size_t)3 * x);
            else
                polvis__display_block(isa, lay, &f, planes, x, y, n, out + (size_t)3 * x);
        }
    }
    return POLVIS_OK;
}
