/* test_simd_shade.c - the vector forms of the shading kernel (SSE2, AVX2: libpolvis/polvis_kern.h,
 * dispatched by polvis_simd.h) against the scalar reference form, bit for bit: shaded bytes, the linear
 * values before encoding, the vector encoder against the rule, and every form's encoding on +-64 ulps
 * around every code threshold. The reduction forms are in test_simd_reduce.c.
 *
 * The expected values are the scalar form's outputs (the reference implementation of the spec's rules,
 * checked against the worked tables and the generated sweep by the other tests); the forms are forced
 * with the internal hook polvis__isa_force (the tests link the static library). A form the CPU lacks is
 * skipped (and says so). Inputs (unit_random.h): random values mixed with edge cases, widths that leave
 * partial blocks and partial vectors.
 *
 * Size: about 11 million shaded pixels and 12 million linear triples per form, over every mode but
 * SANITY (SANITY shaded too: scalar in every form), 2.4 s of CPU.
 * POLVIS_SIMD_SCALE=N multiplies every count by N (e.g. 20 for a long run).
 */
#include "unit_random.h"

/* Variant var of the params of (mode, overlay, k): 0 the 1.0 rules; 1 the cb palette (spec 1.2, 22);
 * 2 a noise floor (24); 3 the raw component form (17.1, POLVIS_RENDER_RAW) and the hsv wheel (21.2). */
static polvis_render_params variant_params(uint32_t var, uint32_t mode, uint32_t overlay, double k)
{
    polvis_render_params rp = unit_render_params(mode, overlay, k);
    rp.palette = var == 1 ? POLVIS_PALETTE_CB : POLVIS_PALETTE_STANDARD;
    rp.min_s0 = var == 2 ? 0.5 : 0.0;
    rp.flags = var == 3 ? POLVIS_RENDER_RAW : 0u;
    rp.wheel = var == 3 ? POLVIS_WHEEL_HSV : POLVIS_WHEEL_CYCLIC;
    return rp;
}

/* Whether variant var can change mode's output (so that the test spends its time where it can fail). */
static int variant_matters(uint32_t var, uint32_t mode)
{
    switch (var) {
    case 1:
        return mode == POLVIS_MODE_PLANE || mode == POLVIS_MODE_S1 || mode == POLVIS_MODE_S2;
    case 3:
        return mode >= POLVIS_MODE_S1;
    default:
        return 1;
    }
}

/* ---- Shading ------------------------------------------------------------------------------------ */

static void shade_forms_equal_scalar(void **state)
{
    const size_t n = 100003u * unit_scale(); /* not a multiple of the block nor of the vector width */
    const uint32_t width = 1009u;
    const uint32_t rows = (uint32_t)(n / width);
    const size_t px = (size_t)width * rows;
    double *rec = malloc(px * POLVIS_REDUCED_STRIDE * sizeof *rec);
    uint8_t *causes = malloc(px), *want = malloc(px * 3), *got = malloc(px * 3);
    static const double exposures[] = { 1.0, 0.18, 3.0, 1e-300, 1e300 };
    size_t p, j;
    uint32_t mode, overlay, var;
    int isa;
    (void)state;
    assert_non_null(rec);
    assert_non_null(causes);
    assert_non_null(want);
    assert_non_null(got);
    for (p = 0; p < px; p++) {
        unit_edge_record(rec + p * POLVIS_REDUCED_STRIDE);
        causes[p] = (uint8_t)(unit_next() % 2u ? 0u : unit_next() % POLVIS_SANITY_CAUSE_COUNT);
    }
    /* every variant of variant_params, variants 1-3 at k = 1 only (raw at every k) */
    for (var = 0; var < 4; var++)
    for (j = 0; j < (var == 0 || var == 3 ? sizeof exposures / sizeof exposures[0] : 1); j++)
        for (mode = POLVIS_MODE_DOP; mode <= POLVIS_MODE_AOLP_DOLP; mode++)
            for (overlay = POLVIS_OVERLAY_NONE; overlay <= POLVIS_OVERLAY_LUMINANCE; overlay++) {
                const polvis_render_params rp = variant_params(var, mode, overlay, exposures[j]);
                if (!variant_matters(var, mode) || (var == 3 && j > 0 && mode >= POLVIS_MODE_AOLP))
                    continue; /* the raw form at every k, the hsv wheel at k = 1 */
                /* every exposure on a fifth of the rows, all rows for k = 1 */
                const uint32_t r = j == 0 ? rows : rows / 5u;
                const double *base = rec + (size_t)(j == 0 ? 0 : (j - 1) * r) * width * POLVIS_REDUCED_STRIDE;
                const uint8_t *cz = causes + (size_t)(j == 0 ? 0 : (j - 1) * r) * width;
                assert_int_equal(polvis__isa_force(POLVIS__ISA_SCALAR), 0);
                assert_result(polvis_shade(&rp, base, cz, width, r, want, (ptrdiff_t)width * 3, NULL),
                              POLVIS_OK);
                for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++) {
                    if (!polvis__isa_available(isa))
                        continue;
                    memset(got, 0xa5, (size_t)width * r * 3);
                    assert_int_equal(polvis__isa_force(isa), 0);
                    assert_result(polvis_shade(&rp, base, cz, width, r, got, (ptrdiff_t)width * 3, NULL),
                                  POLVIS_OK);
                    for (p = 0; p < (size_t)width * r * 3; p++)
                        if (got[p] != want[p]) {
                            const double *x = base + (p / 3) * POLVIS_REDUCED_STRIDE;
                            fail_msg("%s %s/%s var %u k=%g pixel %zu channel %zu: %u, scalar %u; record "
                                     "%a %a %a %a %a cause %u", polvis__isa_name(isa),
                                     polvis_mode_name(mode), polvis_overlay_name(overlay), var,
                                     exposures[j], p / 3, p % 3, got[p], want[p], x[0], x[1], x[2],
                                     x[3], x[4], cz[p / 3]);
                        }
                }
            }
    for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++)
        (void)unit_form_available(isa);
    assert_int_equal(polvis__isa_force(-1), 0);
    free(rec);
    free(causes);
    free(want);
    free(got);
}

/* The linear values the vector forms encode, bit for bit against clamp01 of polvis_shade_linear (the
 * scalar rule, one pixel): the RGB bytes alone would hide a last-bit difference, which changes a code
 * only near a threshold. */
static void linear_values_equal_scalar(void **state)
{
    const size_t blocks = 2500u * unit_scale();
    static const double exposures[] = { 1.0, 0.18, 3.0, 1e-300, 1e300 };
    polvis__soa soa;
    double v[3][POLVIS__BLOCK];
    size_t b, p;
    uint32_t mode, overlay, var;
    int isa, i;
    (void)state;
    for (b = 0; b < blocks; b++) {
        const size_t n = b % 7u == 0 ? 1u + unit_next() % POLVIS__BLOCK : POLVIS__BLOCK;
        const double k = exposures[b % 5u];
        double rec[POLVIS__BLOCK * POLVIS_REDUCED_STRIDE];
        for (p = 0; p < n; p++)
            unit_edge_record(rec + p * POLVIS_REDUCED_STRIDE);
        polvis__soa_load(rec, n, &soa);
        for (var = 0; var < 4; var++) /* every variant of variant_params */
        for (mode = POLVIS_MODE_DOP; mode <= POLVIS_MODE_AOLP_DOLP; mode++)
            for (overlay = POLVIS_OVERLAY_NONE; overlay <= POLVIS_OVERLAY_LUMINANCE; overlay++) {
                const polvis_render_params rp = variant_params(var, mode, overlay, k);
                if (mode == POLVIS_MODE_SANITY || !variant_matters(var, mode))
                    continue; /* SANITY: scalar in every form */
                if (mode >= POLVIS_MODE_AOLP)
                    polvis__soa_wheel(&soa, rp.wheel, n);
                for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++) {
                    if (!polvis__isa_available(isa))
                        continue;
#if defined(__x86_64__) || defined(__i386__)
                    if (isa == POLVIS__ISA_SSE2)
                        polvis__linear_block_sse2(&rp, &soa, n, v);
                    else
                        polvis__linear_block_avx2(&rp, &soa, n, v);
#endif
                    for (p = 0; p < n; p++) {
                        double lin[3];
                        assert_result(polvis_shade_linear(&rp, rec + p * POLVIS_REDUCED_STRIDE,
                                                          rec[p * POLVIS_REDUCED_STRIDE + 4],
                                                          POLVIS_SANITY_CLEAN, lin), POLVIS_OK);
                        for (i = 0; i < 3; i++) {
                            const double want = !(lin[i] > 0.0) ? 0.0 : lin[i] < 1.0 ? lin[i] : 1.0;
                            if (memcmp(&v[i][p], &want, sizeof want) != 0) {
                                const double *x = rec + p * POLVIS_REDUCED_STRIDE;
                                fail_msg("%s %s/%s var %u k=%g: channel %d of (%a %a %a %a, Y %a) is %a, "
                                         "scalar %a", polvis__isa_name(isa), polvis_mode_name(mode),
                                         polvis_overlay_name(overlay), var, k, i, x[0], x[1], x[2], x[3],
                                         x[4], v[i][p], want);
                            }
                        }
                    }
                }
            }
    }
}

/* polvis_shade_many shades outputs of the same F and C together (polvis_render.c polvis__same_colour):
 * runs of one mode that differ in overlay and exposure share, and every parameter that changes F or C
 * (the raw component form's exposure, the palette, the noise floor, the wheel) ends a run. Each output
 * against the scalar form's polvis_shade of it alone. */
static void fused_outputs_equal_scalar(void **state)
{
    enum { W = 131, H = 7, N = 12 };
    static double rec[W * H * POLVIS_REDUCED_STRIDE];
    static uint8_t got[N][W * H * 3], want[W * H * 3];
    polvis_render_params rp[N];
    polvis_shade_output out[N];
    const polvis_shade_output *outp[N];
    size_t p;
    int j, isa;
    (void)state;
    for (p = 0; p < (size_t)W * H; p++)
        unit_edge_record(rec + p * POLVIS_REDUCED_STRIDE);
    for (j = 0; j < N; j++) {
        static const uint32_t mode[N] = { POLVIS_MODE_S2, POLVIS_MODE_S2, POLVIS_MODE_S2, POLVIS_MODE_PLANE,
                                          POLVIS_MODE_PLANE, POLVIS_MODE_DOP, POLVIS_MODE_DOP, POLVIS_MODE_DOP,
                                          POLVIS_MODE_AOLP, POLVIS_MODE_AOLP, POLVIS_MODE_TOP, POLVIS_MODE_TOP };
        rp[j] = unit_render_params(mode[j], (uint32_t)j % 3u, j == 1 ? 2.5 : j == 7 ? 0.3 : 1.0);
        rp[j].flags = j < 2 ? POLVIS_RENDER_RAW : 0u; /* 0, 1: raw, other k; 2: normalised */
        rp[j].palette = j == 4 ? POLVIS_PALETTE_CB : POLVIS_PALETTE_STANDARD;
        rp[j].min_s0 = j == 6 ? 0.5 : 0.0;
        rp[j].wheel = j == 9 ? POLVIS_WHEEL_HSV : POLVIS_WHEEL_CYCLIC;
        polvis_shade_output_init(&out[j]);
        out[j].params = &rp[j];
        out[j].rgb8 = got[j];
        out[j].rgb_stride = W * 3;
        outp[j] = &out[j];
    }
    for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++) {
        if (!unit_form_available(isa))
            continue;
        assert_int_equal(polvis__isa_force(isa), 0);
        assert_result(polvis_shade_many(outp, N, rec, NULL, W, H, NULL), POLVIS_OK);
        assert_int_equal(polvis__isa_force(POLVIS__ISA_SCALAR), 0);
        for (j = 0; j < N; j++) {
            assert_result(polvis_shade(&rp[j], rec, NULL, W, H, want, W * 3, NULL), POLVIS_OK);
            for (p = 0; p < (size_t)W * H * 3; p++)
                if (got[j][p] != want[p])
                    fail_msg("%s: output %d (%s/%s) pixel %zu: %u, alone in the scalar form %u",
                             polvis__isa_name(isa), j, polvis_mode_name(rp[j].mode),
                             polvis_overlay_name(rp[j].overlay), p / 3, got[j][p], want[p]);
        }
    }
    assert_int_equal(polvis__isa_force(-1), 0);
}

/* The vector path's encoder against polvis_encode_srgb8 (the rule, checked by test_pixel.c) at and
 * around every value where a code changes or the linear segment ends, and at random values. */
static void vector_encoder_equals_rule(void **state)
{
    double v[3][POLVIS__BLOCK];
    uint8_t rgb[3 * POLVIS__BLOCK];
    size_t filled = 0, checked = 0, p, q;
    unsigned code;
    int d;
    const size_t randoms = 2000000u * unit_scale();
    (void)state;
#define PUSH(x)                                                                                    \
    do {                                                                                           \
        const double x_ = (x);                                                                     \
        v[filled % 3][filled / 3] = !(x_ > 0.0) ? 0.0 : x_ < 1.0 ? x_ : 1.0;                        \
        if (++filled == 3 * POLVIS__BLOCK) {                                                       \
            polvis__encode_rgb(v, POLVIS__BLOCK, rgb);                                             \
            for (q = 0; q < 3 * POLVIS__BLOCK; q++)                                                \
                if (rgb[q] != polvis_encode_srgb8(v[q % 3][q / 3]))                                \
                    fail_msg("encoder: %a gives %u, the rule %u", v[q % 3][q / 3], rgb[q],          \
                             polvis_encode_srgb8(v[q % 3][q / 3]));                                \
            checked += filled;                                                                     \
            filled = 0;                                                                            \
        }                                                                                          \
    } while (0)
    for (code = 1; code < 256; code++) {
        /* the code threshold: E^-1((code - 0.5) / 255), and its neighbours to +-64 ulps */
        const double e = ((double)code - 0.5) / 255.0;
        const double t = e <= 12.92 * 0.0031308 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
        double a = t, b = t;
        PUSH(t);
        for (d = 0; d < 64; d++) {
            a = nextafter(a, 0.0);
            b = nextafter(b, 2.0);
            PUSH(a);
            PUSH(b);
        }
    }
    {
        double a = 0.0031308, b = 0.0031308;
        PUSH(a);
        for (d = 0; d < 64; d++) {
            a = nextafter(a, 0.0);
            b = nextafter(b, 1.0);
            PUSH(a);
            PUSH(b);
        }
    }
    PUSH(0.0);
    PUSH(1.0);
    PUSH(nextafter(1.0, 0.0));
    PUSH(DBL_MIN);
    PUSH(unit_from_bits(1u));
    for (p = 0; p < randoms; p++)
        PUSH(p % 2u ? unit_uniform() : ldexp(unit_uniform(), -(int)(unit_next() % 30u)));
    while (filled != 0)
        PUSH(unit_uniform());
#undef PUSH
    assert_true(checked > randoms);
}

/* The same values through polvis_shade in every form: CHIRALITY/NONE of (1, 0, 0, x) is C = blue,
 * F = min1(|x| / 1) = x for x in [0, 1], so the blue byte is the code of x and red = green = 0. */
static void every_form_encodes_thresholds_exactly(void **state)
{
    const polvis_render_params rp = unit_render_params(POLVIS_MODE_CHIRALITY, POLVIS_OVERLAY_NONE, 1.0);
    const size_t max = 256u * 129u + 129u + 4u + 100000u;
    double *rec = calloc(max * POLVIS_REDUCED_STRIDE, sizeof *rec);
    uint8_t *rgb = malloc(max * 3);
    size_t n = 0, p;
    unsigned code;
    int d, isa;
    (void)state;
    assert_non_null(rec);
    assert_non_null(rgb);
#define ADD(x) (rec[n * POLVIS_REDUCED_STRIDE] = 1.0, rec[n * POLVIS_REDUCED_STRIDE + 3] = (x), n++)
    for (code = 1; code < 256; code++) {
        const double e = ((double)code - 0.5) / 255.0;
        const double t = e <= 12.92 * 0.0031308 ? e / 12.92 : pow((e + 0.055) / 1.055, 2.4);
        double a = t, b = t;
        ADD(t);
        for (d = 0; d < 64; d++) {
            a = nextafter(a, 0.0);
            b = nextafter(b, 2.0);
            ADD(a);
            ADD(b);
        }
    }
    {
        double a = 0.0031308, b = 0.0031308;
        ADD(a);
        for (d = 0; d < 64; d++) {
            a = nextafter(a, 0.0);
            b = nextafter(b, 1.0);
            ADD(a);
            ADD(b);
        }
    }
    ADD(0.0);
    ADD(1.0);
    ADD(nextafter(1.0, 0.0));
    ADD(unit_from_bits(1u));
    while (n < max)
        ADD(n % 2u ? unit_uniform() : ldexp(unit_uniform(), -(int)(unit_next() % 30u)));
#undef ADD
    for (isa = 0; isa < POLVIS__ISA_COUNT; isa++) {
        if (!unit_form_available(isa))
            continue;
        assert_int_equal(polvis__isa_force(isa), 0);
        memset(rgb, 0x11, n * 3);
        assert_result(polvis_shade(&rp, rec, NULL, (uint32_t)n, 1, rgb, (ptrdiff_t)(3 * n), NULL), POLVIS_OK);
        for (p = 0; p < n; p++) {
            const double x = rec[p * POLVIS_REDUCED_STRIDE + 3];
            if (rgb[3 * p] != 0 || rgb[3 * p + 1] != 0 || rgb[3 * p + 2] != polvis_encode_srgb8(x))
                fail_msg("%s: %a gives (%u, %u, %u), want (0, 0, %u)", polvis__isa_name(isa), x,
                         rgb[3 * p], rgb[3 * p + 1], rgb[3 * p + 2], polvis_encode_srgb8(x));
        }
    }
    assert_int_equal(polvis__isa_force(-1), 0);
    free(rec);
    free(rgb);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vector_encoder_equals_rule),
        cmocka_unit_test(every_form_encodes_thresholds_exactly),
        cmocka_unit_test(shade_forms_equal_scalar),
        cmocka_unit_test(fused_outputs_equal_scalar),
        cmocka_unit_test(linear_values_equal_scalar),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("simd_shade", tests, NULL, NULL);
}
