/* polvis_wheel.c - the AoLP colour wheels of spec 1.2 (section 21).
 *
 * Spec sections: 21.1 (the wheel coordinate t: polanalyser's angle mod pi over pi), 21.2 (wheel `hsv`:
 * OpenCV's 8-bit HSV at S = V = 255 in exact integers), 21.3 (wheel `cyclic`: the nearest entry of the
 * CET-CBC1 table of Appendix F, spec/wheel-cet-cbc1.csv), 21.4 (the sRGB-encoded wheel value to linear
 * light: polvis_wheel_table.c holds lin of every value of both wheels, so no pixel calls pow). The
 * modes that use a wheel (21.5) are shaded by polvis_pixel.c; this file gives the colour W.
 *
 * SPDX-License-Identifier: MIT
 */
#include "polvis_internal.h"

#define POLVIS__PI 3.141592653589793 /* the binary64 value nearest pi (21.1) */

/* (21.1): t in [0, 1) of the angle of (S1, S2), with polanalyser's order of operations. */
static double polvis__wheel_t(double s1, double s2)
{
    double a = 0.5 * atan2(s2, s1);
    if (a != a)
        return 0.0; /* a NaN component: only polvis_wheel_code can pass one (the modes need L > 0) */
    if (a < 0.0)
        a = a + POLVIS__PI;
    if (a == POLVIS__PI)
        a = 0.0;
    return a / POLVIS__PI + 0.0; /* + 0.0: a = -0 (never reached: -0 < 0 is false) gives +0 */
}

/* (21.2): the code triple (R, G, B) of hue step h = trunc(t * 179), 0..178. */
static void polvis__hsv_code(unsigned h, unsigned code[3])
{
    const unsigned s = h / 30u, m = h - 30u * s;
    const unsigned up = (17u * m + 1u) / 2u, down = 255u - (17u * m) / 2u;
    static const unsigned char pick[6][3] = { /* 0: 255, 1: up, 2: down, 3: 0 */
        { 0, 1, 3 }, { 2, 0, 3 }, { 3, 0, 1 }, { 3, 2, 0 }, { 1, 3, 0 }, { 0, 3, 2 }
    };
    const unsigned val[4] = { 255u, up, down, 0u };
    int c;
    for (c = 0; c < 3; c++)
        code[c] = val[pick[s][c]];
}

void polvis__wheel_cell(uint32_t wheel, unsigned cell, double c[3])
{
    int k;
    if (wheel == POLVIS_WHEEL_HSV) {
        unsigned code[3];
        polvis__hsv_code(cell, code);
        for (k = 0; k < 3; k++)
            c[k] = polvis__wheel_hsv_lin[code[k]]; /* (21.4) of code / 255 */
    } else {
        const double *e = polvis__wheel_cbc1_lin[cell & 255u]; /* 256 wraps to entry 0 */
        for (k = 0; k < 3; k++)
            c[k] = e[k]; /* (21.4) of the entry */
    }
}

void polvis__wheel_colour(uint32_t wheel, double s1, double s2, double c[3])
{
    const double t = polvis__wheel_t(s1, s2);
    if (wheel == POLVIS_WHEEL_HSV) /* (21.2): t * 179 < 179, truncation toward zero */
        polvis__wheel_cell(wheel, (unsigned)(t * 179.0), c);
    else /* (21.3): the nearest entry; t * 256 is exact, + 0.5 rounds once */
        polvis__wheel_cell(wheel, (unsigned)(t * 256.0 + 0.5), c);
}

polvis_result polvis_wheel_code(polvis_wheel wheel, double s1, double s2, uint8_t code[3])
{
    double c[3];
    int k;
    if (code == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (wheel > POLVIS_WHEEL_HSV)
        return POLVIS_ERR_BAD_PARAM;
    polvis__wheel_colour(wheel, s1, s2, c);
    for (k = 0; k < 3; k++)
        code[k] = polvis_encode_srgb8(c[k]);
    return POLVIS_OK;
}
