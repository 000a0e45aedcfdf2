/* test_simd_render.c - polvis_render's direct path in every vector form against the scalar reference,
 * bit for bit. Without counts and outside SANITY, a vector form reduces each block straight into the
 * arrays its shading reads (polvis__reduce_block_soa, polvis_reduce.h) and skips the causes; these bytes
 * must be those of the scalar form's polvis_render and of the two-call route polvis_reduce +
 * polvis_shade (scalar), for every mode with a vector form (all but SANITY: DOP, TOP, PLANE,
 * CHIRALITY, the component plots S1..S3 normalised and raw, AOLP and AOLP_DOLP with both wheels, whose
 * colours are computed once per block and must not outlive it), every overlay, both palettes,
 * exposures and a noise floor.
 *
 * Inputs (unit_random.h): the camera's shape (planar float S0, S1, S2 in bands of a few rows, as
 * polvis_camera_band writes them, NaN pixels where a mask is set), a mono layout with S3 read
 * left-handed from a bottom-up double plane, and a spectral BAND layout with channels of weight 0;
 * random values mixed with NaN, infinities, +-0, negative and zero S0, subnormals; widths 1 .. 131 that
 * leave partial blocks and partial vectors. The expected values are the scalar form's outputs.
 *
 * Size: about 0.7 million rendered pixels per form, a quarter of a second. POLVIS_SIMD_SCALE=N multiplies the
 * rows by N.
 */
#include "unit_random.h"

/* A float: an ordinary value of either sign over a few binades, or an edge case. */
static float render_float(void)
{
    const uint64_t r = unit_next();
    switch (r % 16u) {
    case 0: return NAN;
    case 1: return (r & 16u) ? INFINITY : -INFINITY;
    case 2: return (r & 16u) ? 0.0f : -0.0f;
    case 3: return (float)((r & 16u) ? 1.0 : -1.0) * 1e-40f; /* subnormal */
    case 4: return 3e38f;
    default: return (float)((unit_uniform() - 0.5) * ldexp(1.0, (int)(unit_next() % 10u) - 4));
    }
}

/* A camera band's pixel: S0 >= 0 mostly, |S1|, |S2| <= S0 mostly, a masked pixel NaN in all three. */
static void camera_pixel(float *s0, float *s1, float *s2)
{
    const uint64_t kind = unit_next() % 8u;
    if (kind == 0) {
        *s0 = *s1 = *s2 = NAN; /* masked (E.5) */
    } else if (kind == 1) {
        *s0 = render_float(), *s1 = render_float(), *s2 = render_float();
    } else {
        const double a = unit_uniform() * 2.0;
        *s0 = (float)a;
        *s1 = (float)((unit_uniform() - 0.5) * 2.2 * a); /* a DOP a little over 1 now and then */
        *s2 = (float)((unit_uniform() - 0.5) * 2.2 * a);
        if (kind == 2)
            *s0 = (unit_next() & 1u) ? 0.0f : -0.0f;
    }
}

/* Renders with the scalar form (polvis_render, and polvis_reduce + polvis_shade) and with every vector
 * form; each must give the same bytes, also where the rows of rgb end (stride > 3 width). */
static void compare_render(const char *what, const polvis_layout *lay, const polvis_plane *planes,
                           size_t count, uint32_t width, uint32_t rows, const polvis_render_params *rp)
{
    const size_t px = (size_t)width * rows, stride = (size_t)width * 3 + 5;
    double *red = malloc(px * POLVIS_REDUCED_STRIDE * sizeof *red);
    uint8_t *want = malloc(stride * rows), *two = malloc(stride * rows), *got = malloc(stride * rows);
    int isa;
    size_t i;
    assert_non_null(red);
    assert_non_null(want);
    assert_non_null(two);
    assert_non_null(got);
    memset(want, 0x3c, stride * rows);
    memset(two, 0x3c, stride * rows);
    assert_int_equal(polvis__isa_force(POLVIS__ISA_SCALAR), 0);
    assert_result(polvis_render(lay, rp, planes, count, width, rows, want, (ptrdiff_t)stride, NULL), POLVIS_OK);
    assert_result(polvis_reduce(lay, planes, count, width, rows, red, NULL), POLVIS_OK);
    assert_result(polvis_shade(rp, red, NULL, width, rows, two, (ptrdiff_t)stride, NULL), POLVIS_OK);
    for (i = 0; i < stride * rows; i++)
        if (two[i] != want[i])
            fail_msg("%s: reduce + shade byte %zu is %u, render %u", what, i, two[i], want[i]);
    for (isa = POLVIS__ISA_SSE2; isa < POLVIS__ISA_COUNT; isa++) {
        if (!unit_form_available(isa))
            continue;
        assert_int_equal(polvis__isa_force(isa), 0);
        memset(got, 0x3c, stride * rows);
        assert_result(polvis_render(lay, rp, planes, count, width, rows, got, (ptrdiff_t)stride, NULL),
                      POLVIS_OK);
        for (i = 0; i < stride * rows; i++)
            if (got[i] != want[i])
                fail_msg("%s, %s, mode %u overlay %u palette %u wheel %u flags %u floor %g: pixel (%zu, %zu) "
                         "byte %zu is %u, scalar %u", what, polvis__isa_name(isa), rp->mode, rp->overlay,
                         rp->palette, rp->wheel, rp->flags, rp->min_s0, i % stride / 3, i / stride, i % 3,
                         got[i], want[i]);
    }
    assert_int_equal(polvis__isa_force(-1), 0);
    free(red);
    free(want);
    free(two);
    free(got);
}

/* Every mode with a vector form (all but SANITY) and every overlay, exposures, a noise floor, the cb
 * palette (PLANE, S1, S2), the hsv wheel (AOLP, AOLP_DOLP) and raw component plots (S1..S3). */
static void compare_modes(const char *what, const polvis_layout *lay, const polvis_plane *planes, size_t count,
                          uint32_t width, uint32_t rows)
{
    static const double exposures[] = { 1.0, 0.18, 5.0 };
    uint32_t mode, overlay, var;
    for (var = 0; var < 6; var++)
        for (mode = POLVIS_MODE_DOP; mode <= POLVIS_MODE_AOLP_DOLP; mode++)
            for (overlay = POLVIS_OVERLAY_NONE; overlay <= POLVIS_OVERLAY_LUMINANCE; overlay++) {
                const int comp = mode >= POLVIS_MODE_S1 && mode <= POLVIS_MODE_S3;
                const int wheel = mode >= POLVIS_MODE_AOLP;
                polvis_render_params rp = unit_render_params(mode, overlay, exposures[var % 3u]);
                if (mode == POLVIS_MODE_SANITY)
                    continue; /* scalar in every form */
                if (var == 3 && !(mode == POLVIS_MODE_PLANE || mode == POLVIS_MODE_S1 || mode == POLVIS_MODE_S2))
                    continue;
                if (var == 5 && !comp && !wheel)
                    continue;
                rp.palette = var == 3 ? POLVIS_PALETTE_CB : POLVIS_PALETTE_STANDARD;
                rp.min_s0 = var == 4 ? 0.25 : 0.0;
                rp.wheel = var == 5 && wheel ? POLVIS_WHEEL_HSV : POLVIS_WHEEL_CYCLIC;
                rp.flags = var == 5 && comp ? POLVIS_RENDER_RAW : 0u;
                compare_render(what, lay, planes, count, width, rows, &rp);
            }
}

/* The camera's output: planar float S0, S1, S2 of one band (rows x width, row stride width), at
 * widths 1 .. 131 and several band heights. */
static void render_camera_bands(void **state)
{
    static const char *const mono[] = { "S0", "S1", "S2" };
    static const uint32_t widths[] = { 1, 2, 3, 5, 63, 64, 65, 127, 131 };
    polvis_layout *lay = unit_layout(mono);
    size_t w;
    (void)state;
    for (w = 0; w < sizeof widths / sizeof widths[0]; w++) {
        const uint32_t width = widths[w], rows = (uint32_t)((1u + unit_next() % 8u) * unit_scale());
        const size_t px = (size_t)width * rows;
        float *st = malloc(sizeof *st * 3 * px);
        polvis_plane planes[3];
        size_t p;
        int k;
        assert_non_null(st);
        for (p = 0; p < px; p++)
            camera_pixel(&st[p], &st[px + p], &st[2 * px + p]);
        for (k = 0; k < 3; k++)
            planes[k] = unit_plane(st + (size_t)k * px, (ptrdiff_t)sizeof(float),
                                   (ptrdiff_t)(sizeof(float) * width), POLVIS_SAMPLE_FLOAT);
        compare_modes("camera band", lay, planes, 3, width, rows);
        free(st);
    }
    polvis_layout_destroy(lay);
}

/* Mono with S3, left-handed: S0..S2 interleaved floats, S3 a bottom-up double plane. */
static void render_mono_left_handed(void **state)
{
    static const char *const names[] = { "S0", "S1", "S2", "S3" };
    const uint32_t width = 97u, rows = (uint32_t)(40u * unit_scale());
    const size_t px = (size_t)width * rows;
    float *f = malloc(sizeof *f * 3 * px);
    double *d = malloc(sizeof *d * px);
    polvis_layout_params lp;
    polvis_layout *lay;
    polvis_plane planes[4];
    size_t p;
    int k;
    (void)state;
    assert_non_null(f);
    assert_non_null(d);
    for (p = 0; p < px; p++) {
        camera_pixel(&f[3 * p], &f[3 * p + 1], &f[3 * p + 2]);
        d[p] = p % 5u == 0 ? unit_edge_double() : (unit_uniform() - 0.5) * (double)f[3 * p];
    }
    for (k = 0; k < 3; k++)
        planes[k] = unit_plane(f + k, (ptrdiff_t)(3 * sizeof *f), (ptrdiff_t)(3 * sizeof *f * width),
                               POLVIS_SAMPLE_FLOAT);
    planes[3] = unit_plane(d + (size_t)(rows - 1u) * width, (ptrdiff_t)sizeof *d,
                           -(ptrdiff_t)(sizeof *d * width), POLVIS_SAMPLE_DOUBLE);
    polvis_layout_params_init(&lp);
    lp.handedness = "left";
    lay = unit_layout_with(&lp, names);
    compare_modes("mono left-handed", lay, planes, 4, width, rows);
    polvis_layout_destroy(lay);
    free(f);
    free(d);
}

/* Spectral BAND reduction: half planes, two channels inside the band, one outside (weight 0). */
static void render_spectral_band(void **state)
{
    static const char *const names[] = { "S0.400nm", "S0.450nm", "S0.600nm", "S1.400nm", "S1.450nm",
                                         "S1.600nm", "S2.400nm", "S2.450nm", "S2.600nm", "S3.400nm",
                                         "S3.450nm", "S3.600nm" };
    const uint32_t width = 70u, rows = (uint32_t)(30u * unit_scale());
    const size_t px = (size_t)width * rows;
    uint16_t *h = malloc(sizeof *h * 12 * px);
    polvis_layout_params lp;
    polvis_layout *lay;
    polvis_plane planes[12];
    size_t p;
    int k;
    (void)state;
    assert_non_null(h);
    for (p = 0; p < 12 * px; p++)
        h[p] = (uint16_t)(unit_next() % 4u == 0 ? unit_next() : (p < 3 * px ? 0x3800u : 0xb000u) + unit_next() % 0x400u);
    for (k = 0; k < 12; k++)
        planes[k] = unit_plane(h + (size_t)k * px, 2, (ptrdiff_t)(2 * width), POLVIS_SAMPLE_HALF);
    polvis_layout_params_init(&lp);
    lp.reduction = POLVIS_REDUCE_BAND;
    lp.band_min_nm = 390.0;
    lp.band_max_nm = 460.0;
    lay = unit_layout_with(&lp, names);
    compare_modes("spectral band", lay, planes, 12, width, rows);
    polvis_layout_destroy(lay);
    free(h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(render_camera_bands),
        cmocka_unit_test(render_mono_left_handed),
        cmocka_unit_test(render_spectral_band),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("simd_render", tests, NULL, NULL);
}
