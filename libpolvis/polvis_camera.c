/* polvis_camera.c - camera input: demosaicing of Sony polarisation mosaics and linear Stokes vectors
 * from polariser angles by least squares.
 *
 * Spec sections: Appendix E (E.1 superpixel layout, E.2 intensities and the black level, E.3 bit depth,
 * E.4 demosaicing, E.5 saturation, E.6 Stokes from angles). The arithmetic is binary64 in the order the
 * annex states (taps row by row, left to right), so that an independent implementation agrees to the bit.
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_internal.h"

#include <stdlib.h>

/* ---- Parameters -------------------------------------------------------------------------------- */

polvis_result polvis_camera_params_init_size(polvis_camera_params *params, size_t size)
{
    polvis_camera_params def;
    uint32_t tag;
    if (params == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (size < POLVIS_CAMERA_PARAMS_V1_SIZE || size > sizeof def)
        return POLVIS_ERR_BAD_PARAM;
    memset(&def, 0, sizeof def);
    def.mosaic = POLVIS_MOSAIC_SONY_MONO;
    def.bits = 16;
    def.black = 0;
    tag = (uint32_t)size;
    def.size = tag;
    memcpy(params, &def, size);
    return POLVIS_OK;
}

uint32_t polvis_mosaic_plane_count(polvis_mosaic mosaic)
{
    if (mosaic == POLVIS_MOSAIC_SONY_MONO)
        return 4;
    if (mosaic == POLVIS_MOSAIC_SONY_RGB)
        return 12;
    return 0;
}

/* ---- E.1: the superpixel ---------------------------------------------------------------------- */

/* Angle index (0: 0 deg, 1: 45, 2: 90, 3: 135) of the polariser over raw pixel (x, y), row 0 = top:
 * row 0 holds 90, 45, 90, 45, ...; row 1 holds 135, 0, 135, 0, ... */
static unsigned angle_index(uint32_t x, uint32_t y)
{
    static const unsigned idx[2][2] = {{2, 1}, {3, 0}}; /* [y & 1][x & 1] */
    return idx[y & 1u][x & 1u];
}

/* Bayer colour (0 R, 1 G, 2 B) of cell (u, v) of an angle sub-image (RGGB, E.1). */
static unsigned bayer_colour(uint32_t u, uint32_t v)
{
    static const unsigned col[2][2] = {{0, 1}, {1, 2}}; /* [v & 1][u & 1] */
    return col[v & 1u][u & 1u];
}

/* ---- E.4: the interpolation rule ------------------------------------------------------------- */

/* Value of a sparse plane at (x, y) of a w x h grid: the sample itself where the plane has one
 * (cls[i] == want), otherwise sum(w v) / sum(w) over the samples of the plane among the in-image taps
 * (x + dx, y + dy), |dx|, |dy| <= 1, with w = (2 - |dx|)(2 - |dy|), taps row by row (dy = -1, 0, 1),
 * each row left to right. Grid point (x, y) is element y * ystride + x * xstep of `val` and `cls`:
 * xstep 1 for a full plane (E.4.1), 2 for an angle sub-image of the colour mosaic (E.4.2). */
static double interp(const double *val, const unsigned char *cls, size_t xstep, size_t ystride, uint32_t w,
                     uint32_t h, uint32_t x, uint32_t y, unsigned want)
{
    double num = 0.0, den = 0.0;
    int dx, dy;
    if (cls[(size_t)y * ystride + x * xstep] == want)
        return val[(size_t)y * ystride + x * xstep];
    for (dy = -1; dy <= 1; dy++) {
        int64_t yy = (int64_t)y + dy;
        if (yy < 0 || yy >= (int64_t)h)
            continue;
        for (dx = -1; dx <= 1; dx++) {
            int64_t xx = (int64_t)x + dx;
            size_t i;
            double wt;
            if (xx < 0 || xx >= (int64_t)w)
                continue;
            i = (size_t)yy * ystride + (size_t)xx * xstep;
            if (cls[i] != want)
                continue;
            wt = (double)((2 - abs(dx)) * (2 - abs(dy)));
            num = num + wt * val[i];
            den = den + wt;
        }
    }
    return den > 0.0 ? num / den : (double)NAN; /* den = 0 cannot happen for the sizes allowed */
}

/* Mono polarisation demosaicing of a full-resolution plane (E.4.1): 4 angle values per pixel into
 * out[p * out_stride + out_off + a]. */
static void demosaic_mono(const double *val, const unsigned char *cls, uint32_t w, uint32_t h,
                          double *out, size_t out_stride, size_t out_off)
{
    uint32_t x, y;
    unsigned a;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++)
            for (a = 0; a < 4; a++)
                out[((size_t)y * w + x) * out_stride + out_off + a] = interp(val, cls, 1, w, w, h, x, y, a);
}

/* E.2, E.3: the parameters and the mosaic's size and codes; on OK *p holds the parameters with defaults. */
static polvis_result demosaic_check(const polvis_camera_params *params, const uint16_t *raw, size_t raw_stride,
                                    uint32_t width, uint32_t height, const double *out, polvis_camera_params *p)
{
    uint32_t x, y, maxcode;
    size_t n;
    if (params == NULL || raw == NULL || out == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (params->size < POLVIS_CAMERA_PARAMS_V1_SIZE || params->size > sizeof *p)
        return POLVIS_ERR_BAD_PARAM;
    polvis_camera_params_init(p);
    memcpy(p, params, params->size);
    if (polvis_mosaic_plane_count(p->mosaic) == 0 || p->bits < 1 || p->bits > 16)
        return POLVIS_ERR_BAD_PARAM;
    maxcode = (1u << p->bits) - 1u;
    if (p->black >= maxcode)
        return POLVIS_ERR_BAD_PARAM;
    if (raw_stride < width)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (p->mosaic == POLVIS_MOSAIC_SONY_MONO ? (width < 2 || height < 2) : (width < 4 || height < 4))
        return POLVIS_ERR_INVALID_ARGUMENT;
    n = (size_t)width * height;
    if (n / width != height || n > SIZE_MAX / (12 * sizeof(double)))
        return POLVIS_ERR_INVALID_ARGUMENT;
    for (y = 0; y < height; y++)
        for (x = 0; x < width; x++)
            if (raw[(size_t)y * raw_stride + x] > maxcode)
                return POLVIS_ERR_BAD_PARAM;
    return POLVIS_OK;
}

/* E.4.2 stage 1: on each angle sub-image (the pixels of one polariser, every second column and row), the
 * Bayer colours by the rule of interp, written to colour (3 per pixel); cls is scratch for the classes. */
static void demosaic_bayer(const double *val, unsigned char *bcls, uint32_t width, uint32_t height,
                           double *colour)
{
    unsigned ox, oy, c;
    for (oy = 0; oy < 2; oy++)
        for (ox = 0; ox < 2; ox++) {
            uint32_t sw = (width - ox + 1) / 2, sh = (height - oy + 1) / 2, u, v;
            size_t base = (size_t)oy * width + ox; /* the sub-image's first pixel */
            /* the sub-image classes: colours; addressed like sval with x stride 2 */
            for (v = 0; v < sh; v++)
                for (u = 0; u < sw; u++)
                    bcls[(size_t)(2 * v + oy) * width + 2 * u + ox] = (unsigned char)bayer_colour(u, v);
            for (v = 0; v < sh; v++)
                for (u = 0; u < sw; u++)
                    for (c = 0; c < 3; c++) {
                        size_t ci = (size_t)(2 * v + oy) * width + 2 * u + ox;
                        colour[ci * 3 + c] = interp(val + base, bcls + base, 2, 2 * (size_t)width, sw, sh, u,
                                                    v, c);
                    }
        }
}

/* E.5: a pixel is saturated when a raw code within Chebyshev distance `reach` is full scale */
static void demosaic_saturated(const uint8_t *sat_raw, uint32_t width, uint32_t height, uint32_t reach,
                               uint8_t *saturated)
{
    uint32_t x, y;
    for (y = 0; y < height; y++)
        for (x = 0; x < width; x++) {
            uint8_t s = 0;
            uint32_t y0 = y >= reach ? y - reach : 0, y1 = y + reach < height ? y + reach : height - 1;
            uint32_t x0 = x >= reach ? x - reach : 0, x1 = x + reach < width ? x + reach : width - 1;
            uint32_t yy, xx;
            for (yy = y0; yy <= y1 && !s; yy++)
                for (xx = x0; xx <= x1; xx++)
                    if (sat_raw[(size_t)yy * width + xx]) {
                        s = 1;
                        break;
                    }
            saturated[(size_t)y * width + x] = s;
        }
}

polvis_result polvis_demosaic(const polvis_camera_params *params, const uint16_t *raw, size_t raw_stride,
                              uint32_t width, uint32_t height, double *out, uint8_t *saturated)
{
    polvis_camera_params p;
    double *val = NULL, *colour = NULL;
    unsigned char *cls = NULL;
    uint8_t *sat_raw = NULL;
    size_t n, i;
    uint32_t x, y, maxcode, reach;
    double scale;
    polvis_result rc = demosaic_check(params, raw, raw_stride, width, height, out, &p);

    if (rc != POLVIS_OK)
        return rc;
    maxcode = (1u << p.bits) - 1u;
    n = (size_t)width * height;
    val = malloc(n * sizeof *val);
    cls = malloc(n);
    sat_raw = malloc(n);
    if (p.mosaic == POLVIS_MOSAIC_SONY_RGB)
        colour = malloc(n * 3 * sizeof *colour);
    if (!val || !cls || !sat_raw || (p.mosaic == POLVIS_MOSAIC_SONY_RGB && !colour)) {
        free(val);
        free(cls);
        free(sat_raw);
        free(colour);
        return POLVIS_ERR_OUT_OF_MEMORY;
    }
    /* E.2: v = (code - black) / (2^N - 1) */
    scale = (double)maxcode;
    for (y = 0; y < height; y++)
        for (x = 0; x < width; x++) {
            uint16_t c = raw[(size_t)y * raw_stride + x];
            i = (size_t)y * width + x;
            val[i] = ((double)c - (double)p.black) / scale;
            sat_raw[i] = (uint8_t)(c == maxcode);
            cls[i] = (unsigned char)angle_index(x, y);
        }

    if (p.mosaic == POLVIS_MOSAIC_SONY_MONO) {
        demosaic_mono(val, cls, width, height, out, 4, 0);
        reach = 1;
    } else {
        unsigned c;
        demosaic_bayer(val, cls, width, height, colour);
        /* stage 2: each colour plane is a mono polarisation mosaic */
        for (i = 0; i < n; i++)
            cls[i] = (unsigned char)angle_index((uint32_t)(i % width), (uint32_t)(i / width));
        for (c = 0; c < 3; c++) {
            for (i = 0; i < n; i++)
                val[i] = colour[i * 3 + c];
            demosaic_mono(val, cls, width, height, out, 12, (size_t)c * 4);
        }
        reach = 3;
    }
    if (saturated)
        demosaic_saturated(sat_raw, width, height, reach, saturated);
    free(val);
    free(cls);
    free(sat_raw);
    free(colour);
    return POLVIS_OK;
}

/* ---- E.6: Stokes from polariser angles ----------------------------------------------------------- */

/* cos 2t and sin 2t for t in degrees; exact when 2t is a multiple of 90 degrees (E.6). */
static void cos_sin_2t(double t_deg, double *c, double *s)
{
    double d = fmod(2.0 * t_deg, 360.0);
    if (d < 0.0)
        d += 360.0;
    if (d == 0.0) {
        *c = 1.0;
        *s = 0.0;
    } else if (d == 90.0) {
        *c = 0.0;
        *s = 1.0;
    } else if (d == 180.0) {
        *c = -1.0;
        *s = 0.0;
    } else if (d == 270.0) {
        *c = 0.0;
        *s = -1.0;
    } else {
        double r = 2.0 * t_deg * (3.14159265358979323846 / 180.0);
        *c = cos(r);
        *s = sin(r);
    }
}

/* The distinct angles modulo 180 degrees (two angles within 1e-9 degree count as one). */
static size_t distinct_angles(const double *t, size_t n)
{
    size_t i, j, count = 0;
    for (i = 0; i < n; i++) {
        double a = fmod(t[i], 180.0);
        int seen = 0;
        if (a < 0.0)
            a += 180.0;
        for (j = 0; j < i && !seen; j++) {
            double b = fmod(t[j], 180.0), d;
            if (b < 0.0)
                b += 180.0;
            d = fabs(a - b);
            if (d < 1e-9 || 180.0 - d < 1e-9)
                seen = 1;
        }
        if (!seen)
            count++;
    }
    return count;
}

#define POLVIS__MAX_ANGLES 256

polvis_result polvis_stokes_from_angles(const double *angles_deg, size_t n, const double *in, size_t in_stride,
                                        const uint8_t *saturated, size_t pixels, double *out, size_t out_stride)
{
    double a[POLVIS__MAX_ANGLES][3], pinv[3][POLVIS__MAX_ANGLES];
    double m[3][3], inv[3][3], det;
    size_t i, j, k, px;

    if (angles_deg == NULL || in == NULL || out == NULL || n == 0 || pixels == 0)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (n > POLVIS__MAX_ANGLES || in_stride < n || out_stride < 4 ||
        pixels > SIZE_MAX / (in_stride > out_stride ? in_stride : out_stride))
        return POLVIS_ERR_INVALID_ARGUMENT;
    for (i = 0; i < n; i++)
        if (!isfinite(angles_deg[i]))
            return POLVIS_ERR_BAD_PARAM;
    if (n < 3 || distinct_angles(angles_deg, n) < 3)
        return POLVIS_ERR_BAD_PARAM;

    /* A: row i = (1, cos 2t_i, sin 2t_i) / 2 */
    for (i = 0; i < n; i++) {
        double c, s;
        cos_sin_2t(angles_deg[i], &c, &s);
        a[i][0] = 0.5;
        a[i][1] = 0.5 * c;
        a[i][2] = 0.5 * s;
    }
    /* M = A^T A, sums over i in order */
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++) {
            double sum = 0.0;
            for (i = 0; i < n; i++)
                sum = sum + a[i][j] * a[i][k];
            m[j][k] = sum;
        }
    /* M^-1 by cofactors: inv[j][k] = C[k][j] / det */
    inv[0][0] = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    inv[0][1] = m[0][2] * m[2][1] - m[0][1] * m[2][2];
    inv[0][2] = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    inv[1][0] = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    inv[1][1] = m[0][0] * m[2][2] - m[0][2] * m[2][0];
    inv[1][2] = m[0][2] * m[1][0] - m[0][0] * m[1][2];
    inv[2][0] = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    inv[2][1] = m[0][1] * m[2][0] - m[0][0] * m[2][1];
    inv[2][2] = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    det = m[0][0] * inv[0][0] + m[0][1] * inv[1][0] + m[0][2] * inv[2][0];
    if (!(fabs(det) > 0.0) || !isfinite(det))
        return POLVIS_ERR_BAD_PARAM;
    for (j = 0; j < 3; j++)
        for (k = 0; k < 3; k++)
            inv[j][k] = inv[j][k] / det;
    /* P = M^-1 A^T */
    for (j = 0; j < 3; j++)
        for (i = 0; i < n; i++)
            pinv[j][i] = inv[j][0] * a[i][0] + inv[j][1] * a[i][1] + inv[j][2] * a[i][2];

    for (px = 0; px < pixels; px++) {
        const double *v = in + px * in_stride;
        double *o = out + px * out_stride;
        if (saturated && saturated[px]) {
            o[0] = o[1] = o[2] = NAN;
        } else {
            for (j = 0; j < 3; j++) {
                double sum = 0.0;
                for (i = 0; i < n; i++)
                    sum = sum + pinv[j][i] * v[i];
                o[j] = sum;
            }
        }
        o[3] = 0.0;
    }
    return POLVIS_OK;
}

/* ---- E.6a: quarter-wave exposures ----------------------------------------------------------------- */

polvis_result polvis_stokes_from_exposures(const double *angles_deg, const uint8_t *qwp, size_t n,
                                           const double *in, size_t in_stride, const uint8_t *saturated,
                                           size_t pixels, double *out, size_t out_stride)
{
    double a[POLVIS__MAX_ANGLES][4], pinv[4][POLVIS__MAX_ANGLES];
    double m[4][8], big = 0.0;
    size_t i, j, k, px, nq = 0;

    if (angles_deg == NULL || in == NULL || out == NULL || n == 0 || pixels == 0)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (qwp)
        for (i = 0; i < n; i++)
            nq += qwp[i] != 0;
    if (nq == 0)
        return polvis_stokes_from_angles(angles_deg, n, in, in_stride, saturated, pixels, out, out_stride);
    if (n > POLVIS__MAX_ANGLES || in_stride < n || out_stride < 4 ||
        pixels > SIZE_MAX / (in_stride > out_stride ? in_stride : out_stride))
        return POLVIS_ERR_INVALID_ARGUMENT;
    for (i = 0; i < n; i++)
        if (!isfinite(angles_deg[i]))
            return POLVIS_ERR_BAD_PARAM;
    /* A: row i = (1, cos 2t, sin 2t, 0) / 2, or (1, cos 2t, 0, sin 2t) / 2 behind the retarder */
    for (i = 0; i < n; i++) {
        double c, s;
        cos_sin_2t(angles_deg[i], &c, &s);
        a[i][0] = 0.5;
        a[i][1] = 0.5 * c;
        a[i][2] = qwp[i] ? 0.0 : 0.5 * s;
        a[i][3] = qwp[i] ? 0.5 * s : 0.0;
    }
    /* [M | I], M = A^T A summed over i in order */
    for (j = 0; j < 4; j++)
        for (k = 0; k < 4; k++) {
            double sum = 0.0;
            for (i = 0; i < n; i++)
                sum = sum + a[i][j] * a[i][k];
            m[j][k] = sum;
            m[j][k + 4] = j == k ? 1.0 : 0.0;
            if (fabs(sum) > big)
                big = fabs(sum);
        }
    /* Gauss-Jordan elimination, partial pivoting (the largest |pivot|, the first row on ties) */
    for (j = 0; j < 4; j++) {
        size_t piv = j;
        double d;
        for (i = j + 1; i < 4; i++)
            if (fabs(m[i][j]) > fabs(m[piv][j]))
                piv = i;
        if (!(fabs(m[piv][j]) > 1e-12 * big))
            return POLVIS_ERR_BAD_PARAM; /* the exposures do not determine S0..S3 */
        if (piv != j)
            for (k = 0; k < 8; k++) {
                double t = m[j][k];
                m[j][k] = m[piv][k];
                m[piv][k] = t;
            }
        d = m[j][j];
        for (k = 0; k < 8; k++)
            m[j][k] = m[j][k] / d;
        for (i = 0; i < 4; i++)
            if (i != j) {
                double f = m[i][j];
                for (k = 0; k < 8; k++)
                    m[i][k] = m[i][k] - f * m[j][k];
            }
    }
    for (j = 0; j < 4; j++)
        for (i = 0; i < n; i++)
            pinv[j][i] = m[j][4] * a[i][0] + m[j][5] * a[i][1] + m[j][6] * a[i][2] + m[j][7] * a[i][3];
    for (px = 0; px < pixels; px++) {
        const double *v = in + px * in_stride;
        double *o = out + px * out_stride;
        if (saturated && saturated[px]) {
            o[0] = o[1] = o[2] = o[3] = NAN;
            continue;
        }
        for (j = 0; j < 4; j++) {
            double sum = 0.0;
            for (i = 0; i < n; i++)
                sum = sum + pinv[j][i] * v[i];
            o[j] = sum;
        }
    }
    return POLVIS_OK;
}
