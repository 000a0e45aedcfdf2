/* test_simd_wheel.c - the vector forms of the AoLP wheels (libpolvis/polvis_wheelkern.h), which take a
 * pixel's cell from an approximation of atan2 wherever the cell cannot differ from libm's, against the
 * scalar reference polvis__soa_wheel (libm's atan2 for every pixel):
 *
 * 1. the approximation is within 4e-11 of libm's atan2 wherever it says it applies, and says so for no
 *    lane with a component not finite, both 0, or one of 1e300 or more; the soundness argument of
 *    polvis_wheelkern.h needs 3.4e-11 (from the exact angle) and gives the cell a margin of 40x;
 * 2. the colours of every form equal the scalar's bit for bit, for both wheels, at random angles and
 *    magnitudes, at the edge values, at integer pairs (camera data), and at points within a few ulps of
 *    every boundary of both wheels' cells, where only the rule's own atan2 can decide.
 *
 * The expected values are libm's atan2 and the scalar form, the spec's rule (21.1-21.3), checked against
 * the worked tables by test_wheel.c. POLVIS_SIMD_SCALE=N multiplies the counts by N.
 */
#include "unit_random.h"

typedef void (*atan2_fn)(const double *, const double *, double *, int64_t *);
typedef void (*wheel_fn)(polvis__soa *, uint32_t, size_t);

static const atan2_fn forms_atan2[POLVIS__ISA_COUNT] = { NULL, polvis__wheel_atan2_sse2, polvis__wheel_atan2_avx2 };
static const wheel_fn forms_wheel[POLVIS__ISA_COUNT] = { NULL, polvis__soa_wheel_sse2, polvis__soa_wheel_avx2 };

/* A point (x, y) of sample i: random angle and magnitude, an integer pair, an edge value. */
static void sample_point(size_t i, double *x, double *y)
{
    static const double edge[] = { 0.0, -0.0, 1.0, -1.0, 1e-310, -4.9e-324, 1e299, 1e300, -1.7e308,
                                   INFINITY, -INFINITY, NAN, 3.0, 0.5 };
    const size_t ne = sizeof edge / sizeof edge[0];
    const double th = (2.0 * unit_uniform() - 1.0) * 3.141592653589793;
    const double r = ldexp(1.0 + unit_uniform(), (int)(unit_next() % 1600u) - 800);
    switch (i % 4u) {
    case 0:
        *x = r * cos(th);
        *y = r * sin(th);
        break;
    case 1: /* camera data: integers up to 4096 */
        *x = (double)((int)(unit_next() % 8193u) - 4096);
        *y = (double)((int)(unit_next() % 8193u) - 4096);
        break;
    case 2:
        *x = edge[unit_next() % ne];
        *y = unit_next() % 2u ? edge[unit_next() % ne] : r * sin(th);
        break;
    default:
        *x = cos(th);
        *y = sin(th);
        break;
    }
}

static void approximation_within_bound(void **state)
{
    const size_t count = 2000000u * unit_scale();
    double worst = 0.0;
    size_t i, taken = 0;
    int isa, l;
    (void)state;
    for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++) {
        if (!unit_form_available(isa))
            continue;
        for (i = 0; i < count; i += 4) {
            double x[4], y[4], at[4];
            int64_t ok[4];
            for (l = 0; l < 4; l++)
                sample_point(i + (size_t)l, &x[l], &y[l]);
            forms_atan2[isa](y, x, at, ok);
            if (isa == POLVIS__ISA_SSE2)
                forms_atan2[isa](y + 2, x + 2, at + 2, ok + 2);
            for (l = 0; l < 4; l++) {
                const double big = fabs(x[l]) > fabs(y[l]) ? fabs(x[l]) : fabs(y[l]);
                const int applies = isfinite(x[l]) && isfinite(y[l]) && big > 0.0 && big < 1e300;
                if ((ok[l] != 0) != applies)
                    fail_msg("%s: atan2(%a, %a) said %s", polvis__isa_name(isa), y[l], x[l],
                             ok[l] ? "applies" : "does not apply");
                if (ok[l]) {
                    const double e = fabs(at[l] - atan2(y[l], x[l]));
                    worst = e > worst ? e : worst;
                    taken++;
                }
            }
        }
    }
    print_message("  %zu angles: largest |approximation - atan2| %.3g\n", taken, worst);
    assert_true(worst < 4e-11);
}

/* Points within a few ulps of boundary b of a wheel's cells: cyclic u = t 256 + 0.5, hsv u = t 179
 * integer; the angle atan2(y, x) = 2 pi t, less 2 pi above pi. */
static void boundary_point(uint32_t wheel, unsigned b, size_t k, double *x, double *y)
{
    const double t = wheel == POLVIS_WHEEL_HSV ? b / 179.0 : (b - 0.5) / 256.0;
    const double ang = 2.0 * 3.141592653589793 * t;
    const double r = k % 3u == 0 ? (double)(1u + unit_next() % 4096u) : ldexp(1.0, (int)(unit_next() % 64u) - 32);
    int d;
    *x = r * cos(ang);
    *y = r * sin(ang);
    if (k % 3u == 0) { /* rounded to integers, as a camera's */
        *x = floor(*x + 0.5);
        *y = floor(*y + 0.5);
    }
    for (d = (int)(k % 7u); d > 0; d--)
        *y = nextafter(*y, k % 2u ? INFINITY : -INFINITY);
}

static void vector_wheels_equal_scalar(void **state)
{
    const size_t blocks = 20000u * unit_scale();
    static polvis__soa want, got;
    size_t blk, p;
    uint32_t wheel;
    int isa, avail[POLVIS__ISA_COUNT] = {0};
    (void)state;
    for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++)
        avail[isa] = unit_form_available(isa); /* says so once when a form is missing */
    for (wheel = POLVIS_WHEEL_CYCLIC; wheel <= POLVIS_WHEEL_HSV; wheel++)
        for (blk = 0; blk < blocks; blk++) {
            const size_t n = blk % 5u ? POLVIS__BLOCK : 1u + blk % POLVIS__BLOCK;
            memset(&want, 0, sizeof want);
            for (p = 0; p < n; p++) {
                if (blk % 2u)
                    boundary_point(wheel, (unsigned)(unit_next() % (wheel == POLVIS_WHEEL_HSV ? 180u : 257u)),
                                   p, &want.v[1][p], &want.v[2][p]);
                else
                    sample_point(p, &want.v[1][p], &want.v[2][p]);
            }
            want.wheel = POLVIS__NO_WHEEL;
            got = want;
            polvis__soa_wheel(&want, wheel, n);
            for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++) {
                if (!avail[isa])
                    continue;
                got.wheel = POLVIS__NO_WHEEL;
                memset(got.w, 0x5a, sizeof got.w);
                forms_wheel[isa](&got, wheel, n);
                for (p = 0; p < POLVIS__BLOCK; p++)
                    if (memcmp(&got.w[0][p], &want.w[0][p], sizeof(double)) != 0
                        || memcmp(&got.w[1][p], &want.w[1][p], sizeof(double)) != 0
                        || memcmp(&got.w[2][p], &want.w[2][p], sizeof(double)) != 0)
                        fail_msg("%s wheel %u: pixel %zu of %zu (S1 %a, S2 %a): colour (%a, %a, %a), the "
                                 "scalar form's (%a, %a, %a)", polvis__isa_name(isa), wheel, p, n,
                                 want.v[1][p], want.v[2][p], got.w[0][p], got.w[1][p], got.w[2][p],
                                 want.w[0][p], want.w[1][p], want.w[2][p]);
                assert_int_equal(got.wheel, wheel);
            }
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(approximation_within_bound),
        cmocka_unit_test(vector_wheels_equal_scalar),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
