/* test_simd_encode.c - the soundness of the AVX2 sRGB encoder (libpolvis/polvis_kern.h
 * polvis__k_encode8), which takes floor(y) of a binary32 approximation y of the rule's 255 E(v) + 0.5
 * (spec R13) wherever y lies at least POLVIS__ENC_DELTA from an integer, and applies the rule elsewhere.
 * That is exact for every double v if the approximation is never POLVIS__ENC_DELTA away from the rule:
 *
 * 1. every binary32 f of the upper segment: |y8(f) - y(f)| < POLVIS__ENC_DELTA - 1e-5, with y(f) the
 *    rule's binary64 value (pow of the C library, as polvis_encode_srgb8 evaluates it);
 * 2. the rounding of a double v to f moves the rule's y by less than 1e-5: y'(v) v = 112.1 v^(5/12)
 *    <= 112.1 and |f - v| <= 2^-24 v, so 6.7e-6 (checked here on random doubles and on each side of
 *    every binary32 the segment holds near a code threshold).
 *
 * The codes themselves (every form against the rule, around every threshold and at random values) are
 * checked by test_simd_shade.c. make check visits one binary32 in POLVIS_SWEEP_EVERY (8) of part 1,
 * make check-full every one of the 81 million (about 2 s). The expected values come from the C
 * library's pow through the rule's written formula, not from the encoder.
 */
#include "unit_random.h"

/* The rule's y of (spec R13) for the upper segment: 255 (1.055 v^(1/2.4) - 0.055) + 0.5 in binary64. */
static double rule_y(double v)
{
    return 255.0 * (1.055 * pow(v, 1.0 / 2.4) - 0.055) + 0.5;
}

static uint32_t float_bits(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

static float bits_float(uint32_t b)
{
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

static uint32_t sweep_every(void)
{
    const char *e = getenv("POLVIS_SWEEP_EVERY");
    const long v = e != NULL ? strtol(e, NULL, 10) : 1;
    return v >= 1 ? (uint32_t)v : 1u;
}

/* Part 1: from the binary32 below 0.0031308 (where a double just above it may round to) up to 1. */
static void approximation_within_delta_on_every_float(void **state)
{
    const uint32_t first = float_bits(0.0031308f) - 1u, last = float_bits(1.0f), every = sweep_every();
    double worst = 0.0, at = 0.0;
    uint32_t b = first, n = 0, k;
    float f[8], y[8];
    (void)state;
    if (!unit_form_available(POLVIS__ISA_AVX2))
        skip();
    while (b <= last) {
        for (k = 0; k < 8; k++, b = b + every <= last ? b + every : last)
            f[k] = bits_float(b);
        polvis__enc_y8_avx2(f, y);
        for (k = 0; k < 8; k++) {
            const double err = fabs((double)y[k] - rule_y((double)f[k]));
            if (err > worst) {
                worst = err;
                at = (double)f[k];
            }
        }
        n += 8;
        if (f[7] == 1.0f)
            break;
    }
    print_message("  %u binary32 values (one in %u): largest |y8 - y| %.3g at %a; delta %.3g\n", n, every,
                  worst, at, (double)POLVIS__ENC_DELTA);
    assert_true(n > (last - first) / every);
    if (!(worst < (double)POLVIS__ENC_DELTA - 1e-5))
        fail_msg("the approximation is %.3g from the rule at %a: not within delta - 1e-5", worst, at);
}

/* Part 2: |y(v) - y(float(v))| < 1e-5 for doubles at random, and on both sides of the binary32 values
 * that lie closest to each code threshold. */
static void rounding_to_binary32_moves_y_little(void **state)
{
    const size_t randoms = 1000000u * unit_scale();
    double worst = 0.0;
    size_t p;
    (void)state;
    for (p = 0; p < randoms + 2u * 246u; p++) {
        double v;
        if (p < randoms) {
            v = 0.0031308 + (1.0 - 0.0031308) * unit_uniform();
        } else { /* a double half a binary32 ulp from the threshold of code 10 + (p - randoms) / 2 */
            const double e = ((double)(10u + (unsigned)(p - randoms) / 2u) - 0.5) / 255.0;
            const double t = pow((e + 0.055) / 1.055, 2.4);
            const float ft = (float)t;
            const double ulp = (double)nextafterf(ft, 2.0f) - (double)ft;
            v = (double)ft + ((p - randoms) % 2u ? 0.5 : -0.5) * ulp;
        }
        if (!(v > 0.0031308) || v > 1.0)
            continue;
        {
            const double d = fabs(rule_y(v) - rule_y((double)(float)v));
            worst = d > worst ? d : worst;
        }
    }
    print_message("  largest |y(v) - y(float(v))| %.3g\n", worst);
    assert_true(worst < 1e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(approximation_within_delta_on_every_float),
        cmocka_unit_test(rounding_to_binary32_moves_y_little),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
