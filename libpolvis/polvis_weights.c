/* polvis_weights.c - the reduction and grey weights: how they are built and where they are applied.
 *
 * Spec sections: 4.1-4.3 (MEAN, CHANNEL and BAND reduction weights, R5), 4.4 (spectral cell widths,
 * R6), 4.6 (recorded reduction text, R5), 9.1 and 9.2 (grey weights, from chromaticities for RGB,
 * R7; the spectral ybar of 9.3 is polvis_cie.c) - built once per layout, for polvis_layout_create;
 * and 4.5 (the reduced vector, with the handedness sign of 2.5, R4) and 9.1 (the grey luminance Y),
 * computed per block of pixels for the batch calls of polvis_render.c, with the sanity causes of
 * spec 10 (polvis_sanity.h) and the sample types of 2.3.
 *
 * SPDX-License-Identifier: MIT
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "polvis_internal.h"
#include "polvis_sanity.h"

/* ==== Building the weights (once per layout) ======================================================= */

/* ---- Reduction weights (spec R5, R6) ------------------------------------------------------------ */

/* spec 4.4: spectral cell widths Delta_i, kept in lay->c until polvis__grey_weights. */
static void polvis__cell_widths(polvis_layout *lay)
{
    const double *l = lay->lambda_nm;
    const uint32_t n = lay->n;
    uint32_t j;
    if (n == 1) {
        lay->c[0] = 1.0;
        return;
    }
    lay->c[0] = l[1] - l[0];
    lay->c[n - 1] = l[n - 1] - l[n - 2];
    for (j = 1; j + 1 < n; j++)
        lay->c[j] = (l[j + 1] - l[j - 1]) / 2.0;
}

/* %.17g written with '.' as the radix whatever LC_NUMERIC says: printf's output for a double holds
 * only digits, '+', '-', 'e', "inf"/"nan" and the locale's radix (one or more bytes), so any other
 * run of bytes is the radix. (No localeconv(): it is not thread-safe.) */
static void polvis__g17(char *out, size_t size, double v)
{
    char tmp[64];
    size_t i = 0, o = 0;
    (void)snprintf(tmp, sizeof tmp, "%.17g", v);
    while (tmp[i] != '\0' && o + 1 < size) {
        if (strchr("0123456789+-einfaINFA", tmp[i]) != NULL) {
            out[o++] = tmp[i++];
        } else {
            out[o++] = '.';
            while (tmp[i] != '\0' && strchr("0123456789+-einfaINFA", tmp[i]) == NULL)
                i++;
        }
    }
    out[o] = '\0';
}

/* spec 4.2: the channel named by `want` (a suffix as written, "S0" for mono, or for spectral
 * layouts a plain decimal number of nm). Sets *hit (n when there is none); -1 on OUT_OF_MEMORY. */
static int polvis__find_channel(const polvis_layout *lay, const char *want, uint32_t *hit)
{
    const uint32_t n = lay->n;
    uint32_t j;
    *hit = n;
    if (lay->kind == POLVIS_LAYOUT_MONO) {
        if (strcmp(want, "S0") == 0)
            *hit = 0;
        return 0;
    }
    for (j = 0; j < n && *hit == n; j++)
        if (strcmp(want, lay->suffix[j]) == 0)
            *hit = j;
    if (*hit == n && lay->kind == POLVIS_LAYOUT_SPECTRAL) {
        double fm = 0.0;
        const int r = polvis__decimal_nm_to_fm(want, &fm, &lay->alloc);
        if (r < 0)
            return -1;
        for (j = 0; r == 1 && j < n && *hit == n; j++)
            if ((double)lay->lambda_fm[j] == fm)
                *hit = j;
    }
    return 0;
}

/* spec 4.2 and 4.6: CHANNEL, w = 1 for the chosen channel; text "channel:<suffix>". */
static polvis_result polvis__channel_weights(polvis_layout *lay, const char *want,
                                             const polvis__detail *d)
{
    const uint32_t n = lay->n;
    uint32_t hit;
    if (polvis__find_channel(lay, want, &hit) != 0)
        return POLVIS_ERR_OUT_OF_MEMORY;
    if (hit == n) {
        polvis__say(d, "layer '%s' has no channel '%s' (S0 channels: '%s'%s%s%s)", lay->layer, want,
                    lay->suffix[0], n > 1 ? " .. '" : "", n > 1 ? lay->suffix[n - 1] : "",
                    n > 1 ? "'" : "");
        return POLVIS_ERR_NO_SUCH_CHANNEL;
    }
    lay->w[hit] = 1.0;
    lay->reduction_text = polvis__malloc(&lay->alloc, strlen(lay->suffix[hit]) + 9);
    if (lay->reduction_text != NULL) {
        memcpy(lay->reduction_text, "channel:", 8);
        strcpy(lay->reduction_text + 8, lay->suffix[hit]);
    }
    return POLVIS_OK;
}

/* spec 4.3 and 4.6: BAND [a, b], w_i = Delta_i inside (in integer fm), 0 outside; text
 * "band:<a>-<b>nm". */
static polvis_result polvis__band_weights(polvis_layout *lay, double a, double b,
                                          const polvis__detail *d)
{
    char ta[64], tb[64], text[160];
    double a_fm, b_fm;
    uint32_t j, inside = 0;
    if (lay->kind != POLVIS_LAYOUT_SPECTRAL) {
        polvis__say(d, "band reduction needs a spectral layout; layer '%s' is %s", lay->layer,
                    polvis_layout_kind_name(lay->kind));
        return POLVIS_ERR_BAD_BAND;
    }
    polvis__g17(ta, sizeof ta, a);
    polvis__g17(tb, sizeof tb, b);
    if (!isfinite(a) || !isfinite(b) || !(a <= b)) {
        polvis__say(d, "band %s-%s nm: limits must be finite with min <= max", ta, tb);
        return POLVIS_ERR_BAD_BAND;
    }
    a_fm = round(a * 1e6);
    b_fm = round(b * 1e6);
    for (j = 0; j < lay->n; j++) {
        const double l = (double)lay->lambda_fm[j];
        if (a_fm <= l && l <= b_fm) {
            lay->w[j] = lay->c[j];
            inside++;
        }
    }
    if (inside == 0) {
        polvis__say(d, "band %s-%s nm holds no channel of layer '%s'", ta, tb, lay->layer);
        return POLVIS_ERR_BAD_BAND;
    }
    (void)snprintf(text, sizeof text, "band:%s-%snm", ta, tb);
    lay->reduction_text = polvis__strndup(&lay->alloc, text, strlen(text));
    return POLVIS_OK;
}

polvis_result polvis__reduction_weights(polvis_layout *lay, const polvis_layout_params *params,
                                        const polvis__detail *d)
{
    const int spectral = lay->kind == POLVIS_LAYOUT_SPECTRAL;
    polvis_result rc = POLVIS_OK;
    uint32_t j;
    if (spectral)
        polvis__cell_widths(lay);
    if (params->reduction == POLVIS_REDUCE_MEAN) { /* spec 4.1: 1, or Delta_i for spectral */
        for (j = 0; j < lay->n; j++)
            lay->w[j] = spectral ? lay->c[j] : 1.0;
        lay->reduction_text = polvis__strndup(&lay->alloc, "mean", 4);
    } else if (params->reduction == POLVIS_REDUCE_CHANNEL) {
        rc = polvis__channel_weights(lay, params->channel, d);
    } else {
        rc = polvis__band_weights(lay, params->band_min_nm, params->band_max_nm, d);
    }
    if (rc == POLVIS_OK && lay->reduction_text == NULL)
        rc = POLVIS_ERR_OUT_OF_MEMORY;
    if (rc == POLVIS_ERR_OUT_OF_MEMORY)
        polvis__say(d, "out of memory");
    if (rc != POLVIS_OK)
        return rc;
    lay->w_sum = 0.0;
    for (j = 0; j < lay->n; j++)
        lay->w_sum += lay->w[j];
    if (!(lay->w_sum > 0.0) || !isfinite(lay->w_sum)) {
        /* Only reachable when wavelengths collapse to one binary64 value in nm. */
        polvis__say(d, "layer '%s': wavelengths too close to give cell widths", lay->layer);
        return POLVIS_ERR_BAD_WAVELENGTH;
    }
    return POLVIS_OK;
}

/* ---- Grey weights (spec R7) --------------------------------------------------------------------- */

static double polvis__det3(double m[3][3])
{
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
         - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
         + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* spec 9.2: Y row of the RGB -> XYZ matrix: columns P_j = (x_j/y_j, 1, (1-x_j-y_j)/y_j), white
 * W = (wx/wy, 1, (1-wx-wy)/wy); solve M S = W by Cramer's rule; Y row = (S_r, S_g, S_b) since each
 * column has Y = 1. Returns 0, or -1 when the matrix is singular or a weight not finite. */
static int polvis__chromaticity_weights(const float *ch, double y_row[3])
{
    double m[3][3], w[3], d;
    int j, r;
    for (j = 0; j < 4; j++) {
        const double x = (double)ch[2 * j], y = (double)ch[2 * j + 1];
        double col[3];
        if (!isfinite(x) || !isfinite(y) || y == 0.0)
            return -1;
        col[0] = x / y;
        col[1] = 1.0;
        col[2] = ((1.0 - x) - y) / y;
        for (r = 0; r < 3; r++) {
            if (j < 3)
                m[r][j] = col[r];
            else
                w[r] = col[r];
        }
    }
    d = polvis__det3(m);
    if (!(d != 0.0) || !isfinite(d))
        return -1;
    for (j = 0; j < 3; j++) {
        double mj[3][3];
        memcpy(mj, m, sizeof mj);
        for (r = 0; r < 3; r++)
            mj[r][j] = w[r];
        y_row[j] = polvis__det3(mj) / d;
        /* Spec 9.2: a negative weight means the white point lies outside the primaries' triangle
         * (this also rejects nearly collinear primaries, whose determinant is tiny but not 0). */
        if (!isfinite(y_row[j]) || y_row[j] < 0.0)
            return -1;
    }
    return 0;
}

/* spec 9.2: RGB grey weights, from the chromaticities when given, else Rec. 709's. */
static polvis_result polvis__rgb_grey(polvis_layout *lay, const float *ch, const polvis__detail *d)
{
    double yr[3];
    if (ch == NULL) {
        lay->c[0] = 0.2126;
        lay->c[1] = 0.7152;
        lay->c[2] = 0.0722;
        return POLVIS_OK;
    }
    if (polvis__chromaticity_weights(ch, yr) != 0) {
        polvis__say(d, "chromaticities (%g %g, %g %g, %g %g, %g %g) give no valid RGB to XYZ matrix",
                    (double)ch[0], (double)ch[1], (double)ch[2], (double)ch[3], (double)ch[4],
                    (double)ch[5], (double)ch[6], (double)ch[7]);
        return POLVIS_ERR_BAD_CHROMATICITIES;
    }
    lay->c[0] = yr[0];
    lay->c[1] = yr[1];
    lay->c[2] = yr[2];
    return POLVIS_OK;
}

polvis_result polvis__grey_weights(polvis_layout *lay, const polvis_layout_params *params,
                                   const polvis__detail *d)
{
    const uint32_t n = lay->n;
    uint32_t j;
    switch (lay->kind) {
    case POLVIS_LAYOUT_MONO:
    case POLVIS_LAYOUT_GENERIC:
        for (j = 0; j < n; j++)
            lay->c[j] = 1.0;
        break;
    case POLVIS_LAYOUT_RGB: {
        const polvis_result rc = polvis__rgb_grey(lay, params->chromaticities, d);
        if (rc != POLVIS_OK)
            return rc;
        break;
    }
    case POLVIS_LAYOUT_XYZ:
        lay->c[0] = 0.0;
        lay->c[1] = 1.0;
        lay->c[2] = 0.0;
        break;
    default: { /* SPECTRAL (spec 9.1, 9.3): c_i = ybar(l_i) * Delta_i, or Delta_i when they sum to 0 */
        double s = 0.0;
        for (j = 0; j < n; j++)
            s += polvis_cie_ybar(lay->lambda_nm[j]) * lay->c[j];
        if (s != 0.0)
            for (j = 0; j < n; j++)
                lay->c[j] = polvis_cie_ybar(lay->lambda_nm[j]) * lay->c[j];
        break;
    }
    }
    lay->c_sum = 0.0;
    for (j = 0; j < n; j++)
        lay->c_sum += lay->c[j];
    if (lay->c_sum == 0.0 || !isfinite(lay->c_sum)) {
        if (lay->kind == POLVIS_LAYOUT_RGB) {
            polvis__say(d, "chromaticities give grey weights summing to %g", lay->c_sum);
            return POLVIS_ERR_BAD_CHROMATICITIES;
        }
        /* spectral only: every cell width 0 (wavelengths equal in binary64 nm) */
        polvis__say(d, "layer '%s': wavelengths too close to give cell widths", lay->layer);
        return POLVIS_ERR_BAD_WAVELENGTH;
    }
    return POLVIS_OK;
}

/* ==== Applying the weights (per block of pixels) =================================================== */

/* ---- Reduction (spec 4.5 and 9.1, with 2.5 and 10) ------------------------------------------------ */

static double polvis__pow2_inverse(double d)
{
    int e;
    if (!(d > 0.0) || !isfinite(d) || frexp(d, &e) != 0.5 || e < -1020 || e > 1022)
        return 0.0;
    return 1.0 / d;
}

void polvis__red_init(polvis__red *r, const polvis_layout *lay)
{
    r->lay = lay;
    r->w_inv = polvis__pow2_inverse(lay->w_sum);
    r->c_inv = polvis__pow2_inverse(lay->c_sum);
}

/* The kernel itself is polvis_reduce.h (shared with the AVX2 form). */
#include "polvis_reduce.h"

/* A block of n pixels: full blocks get the constant trip count. */
void polvis__reduce_block(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                          uint32_t y, size_t n, double *reduced, uint8_t *causes)
{
    if (n == POLVIS__BLOCK)
        polvis__reduce_n(red, planes, x0, y, POLVIS__BLOCK, reduced, causes, NULL);
    else
        polvis__reduce_n(red, planes, x0, y, n, reduced, causes, NULL);
}

/* The same records as polvis__reduce_block, into a polvis__soa (polvis_simd.h). */
void polvis__reduce_block_soa(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                              uint32_t y, size_t n, polvis__soa *soa)
{
    if (n == POLVIS__BLOCK)
        polvis__reduce_n(red, planes, x0, y, POLVIS__BLOCK, NULL, NULL, soa);
    else
        polvis__reduce_n(red, planes, x0, y, n, NULL, NULL, soa);
}
