/* polvis_wheelkern.h - the AoLP wheels' colours of a block (spec 21.1-21.3) in vector form, written once
 * for any vector width. Not installed. Included by polvis_kern_sse2.c and polvis_kern_avx2.c after
 * polvis_kern.h (whose lane helpers and k_* operations it uses).
 *
 * The rule's cell of a pixel is trunc(u) of u = t 256 + 0.5 (cyclic, 21.3, entry u mod 256) or u = t 179
 * (hsv, 21.2), t = a / pi of (21.1), a = 0.5 atan2(S2, S1) with libm's atan2. Here atan2 is approximated
 * (polvis__k_atan2: within 3.4e-11 of the exact angle), t and u are computed by the rule's steps from
 * it, and trunc(u) is taken where u lies at least POLVIS__WHEEL_DELTA (2^-24) from an integer: the
 * approximation moves u by at most 256 / (2 pi) 3.4e-11 = 1.4e-9 from the exact u, libm's atan2 (within
 * an ulp of the exact angle) by less than 1e-13, so there both give the same cell. Every other lane
 * (about 1 in 8 million, and every lane with S1 or S2 not finite, both 0, or one above 1e300 in
 * magnitude) gets polvis__wheel_colour, the rule itself. tests/unit/test_simd_wheel.c checks the
 * approximation's bound and the colours against the scalar polvis__soa_wheel bit for bit.
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef POLVIS_WHEELKERN_H
#define POLVIS_WHEELKERN_H

#include "polvis_kern.h"

#define POLVIS__WHEEL_DELTA (1.0 / 16777216.0)

/* m ? a : b per lane (m all ones or all zeros). */
static POLVIS__INLINE kvd polvis__k_sel(kvd m, kvd a, kvd b)
{
    return k_or(k_and(m, a), k_casti_pd(k_i_andnot(k_castpd_i(m), k_castpd_i(b))));
}

/* atan2(y, x) within 3.4e-11 where *ok (x and y finite, not both 0, the larger magnitude below 1e300):
 * the octant's ratio z = min/max, or (min - max)/(min + max) above tan(pi/8), so |z| <= tan(pi/8);
 * atan(z) = z + z^3 P(z^2), P of degree 5 interpolating at the Chebyshev nodes of [0, tan^2(pi/8)];
 * then the octant's and the quadrant's sums. */
static POLVIS__INLINE kvd polvis__k_atan2(kvd y, kvd x, kvd *ok)
{
    const kvd ax = polvis__k_abs(x), ay = polvis__k_abs(y);
    const kvd swap = k_gt(ay, ax);
    const kvd num = polvis__k_sel(swap, ax, ay), den = polvis__k_sel(swap, ay, ax);
    const kvd big = k_gt(num, k_mul(k_set1(0x1.a827999fcef32p-2), den));
    const kvd z = k_div(polvis__k_sel(big, k_sub(num, den), num), polvis__k_sel(big, k_add(num, den), den));
    const kvd w = k_mul(z, z);
    kvd p = k_set1(0x1.9d8b1fcf0a2f7p-5), at;
    p = k_add(k_mul(p, w), k_set1(-0x1.614447e101503p-4));
    p = k_add(k_mul(p, w), k_set1(0x1.c57bad05ec1f1p-4));
    p = k_add(k_mul(p, w), k_set1(-0x1.248a1730869d6p-3));
    p = k_add(k_mul(p, w), k_set1(0x1.99997b13af3a2p-3));
    p = k_add(k_mul(p, w), k_set1(-0x1.5555554c0adb4p-2));
    at = k_add(z, k_mul(k_mul(z, w), p));
    at = polvis__k_sel(big, k_add(k_set1(0.7853981633974483), at), at);  /* pi/4 + atan(z) */
    at = polvis__k_sel(swap, k_sub(k_set1(1.5707963267948966), at), at); /* pi/2 - ... */
    at = polvis__k_sel(k_lt(x, k_zero()), k_sub(k_set1(3.141592653589793), at), at);
    at = k_or(at, k_and(y, k_set1(-0.0))); /* at >= +0 here: the sign of y, -0 included, as atan2's */
    *ok = k_and(k_and(polvis__k_finite(x), polvis__k_finite(y)),
                k_and(k_gt(den, k_zero()), k_lt(den, k_set1(1e300))));
    return at;
}

/* u of the wheel (above) from the angle at by the steps of (21.1); *sure: the lanes of *ok whose u lies
 * at least POLVIS__WHEEL_DELTA from an integer (u < 2^52: adding and subtracting 2^52 rounds it). */
static POLVIS__INLINE kvd polvis__k_wheel_u(uint32_t wheel, kvd at, kvd ok, kvd *sure)
{
    const kvd pi = k_set1(3.141592653589793), two52 = k_set1(4503599627370496.0);
    kvd a = k_mul(k_set1(0.5), at), t, u;
    a = polvis__k_sel(k_lt(a, k_zero()), k_add(a, pi), a);
    a = polvis__k_sel(k_eq(a, pi), k_zero(), a);
    t = k_div(a, pi);
    u = wheel == POLVIS_WHEEL_HSV ? k_mul(t, k_set1(179.0)) : k_add(k_mul(t, k_set1(256.0)), k_set1(0.5));
    *sure = k_and(ok, k_le(k_set1(POLVIS__WHEEL_DELTA), polvis__k_abs(k_sub(u, k_sub(k_add(u, two52), two52)))));
    return u;
}

/* polvis__soa_wheel (polvis_simd.h) in vector form: the same colours, bit for bit. */
void POLVIS__K(polvis__soa_wheel)(polvis__soa *soa, uint32_t wheel, size_t n)
{
    size_t p, l;
    if (soa->wheel == wheel)
        return;
    for (p = 0; p < n; p += KW) {
        const kvd x = k_loadu(soa->v[1] + p), y = k_loadu(soa->v[2] + p);
        kvd ok, sure, u;
        double us[KW];
        int64_t ss[KW];
        u = polvis__k_atan2(y, x, &ok); /* the angle, then its u */
        u = polvis__k_wheel_u(wheel, u, ok, &sure);
        k_storeu(us, u);
        k_i_storeu(ss, k_castpd_i(sure));
        for (l = 0; l < KW && p + l < n; l++) {
            double c[3];
            if (ss[l] == 0) {
                polvis__wheel_colour(wheel, soa->v[1][p + l], soa->v[2][p + l], c);
            } else {
                polvis__wheel_cell(wheel, (unsigned)us[l], c); /* u >= 0: trunc(u) */
            }
            soa->w[0][p + l] = c[0];
            soa->w[1][p + l] = c[1];
            soa->w[2][p + l] = c[2];
        }
    }
    for (p = n; p < POLVIS__BLOCK; p++)
        soa->w[0][p] = soa->w[1][p] = soa->w[2][p] = 0.0;
    soa->wheel = wheel;
}

/* polvis__k_atan2 of KW lanes, for the tests (polvis_simd.h): at[l], and ok[l] != 0 where it applies. */
void POLVIS__K(polvis__wheel_atan2)(const double *y, const double *x, double *at, int64_t *ok)
{
    kvd k;
    k_storeu(at, polvis__k_atan2(k_loadu(y), k_loadu(x), &k));
    k_i_storeu(ok, k_castpd_i(k));
}

#endif /* POLVIS_WHEELKERN_H */
