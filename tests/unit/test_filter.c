/* test_filter.c - spec 1.1: the polariser simulation and intensity image of libpolvis/polvis_filter.c
 * (spec 16, polvis_filter_intensity, polvis_filter_render). The Stokes component plots (spec 17) are
 * mode colours, in test_pixel.c. Expected values are physics (Malus's law for an ideal polariser: a fully polarised beam at
 * angle psi through a polariser at theta passes cos^2(theta - psi); half of unpolarised light passes)
 * or hand-computed codes of spec 11.1 (0.5 -> 188, 0.25 -> 137, 1 -> 255). And polvis_filter_render, which
 * works on blocks of pixels, against the rule pixel by pixel (polvis_filter_intensity and
 * polvis_encode_srgb8) on random and edge-case samples of every filter. */
#include "unit_random.h"

#define PI 3.14159265358979323846

static double through(uint32_t filter, double theta, double s0, double s1, double s2, double s3)
{
    polvis_filter_params fp;
    double s[4], i = -1.0;
    s[0] = s0;
    s[1] = s1;
    s[2] = s2;
    s[3] = s3;
    polvis_filter_params_init(&fp);
    fp.filter = filter;
    fp.angle_deg = theta;
    assert_result(polvis_filter_intensity(&fp, s, &i), POLVIS_OK);
    return i;
}

static void malus_law_for_linear_states(void **state_)
{
    static const double psis[] = { 0.0, 22.5, 45.0, 60.0, 90.0, 135.0, 170.0 };
    static const double thetas[] = { 0.0, 10.0, 45.0, 90.0, 135.0, 200.0, -30.0, 359.0 };
    size_t a, b;
    (void)state_;
    for (a = 0; a < sizeof psis / sizeof psis[0]; a++)
        for (b = 0; b < sizeof thetas / sizeof thetas[0]; b++) {
            const double psi = psis[a] * PI / 180.0, th = thetas[b] * PI / 180.0;
            const double want = 2.0 * cos(th - psi) * cos(th - psi); /* S0 = 2 */
            assert_dbl_near(through(POLVIS_FILTER_LINEAR, thetas[b], 2.0, 2.0 * cos(2.0 * psi),
                                    2.0 * sin(2.0 * psi), 0.0) + 1.0, want + 1.0, 1e-12);
        }
    /* exact at multiples of 45 degrees: H through a vertical polariser passes nothing */
    assert_dbl_eq(through(POLVIS_FILTER_LINEAR, 90.0, 1.0, 1.0, 0.0, 0.0), 0.0);
    assert_dbl_eq(through(POLVIS_FILTER_LINEAR, 45.0, 1.0, 0.0, 1.0, 0.0), 1.0);  /* '/' passes '/' */
    assert_dbl_eq(through(POLVIS_FILTER_LINEAR, 135.0, 1.0, 0.0, 1.0, 0.0), 0.0);
    assert_dbl_eq(through(POLVIS_FILTER_LINEAR, -45.0, 1.0, 0.0, -1.0, 0.0), 1.0);
}

static void unpolarised_light_passes_half_and_circular_filters_select_handedness(void **state_)
{
    (void)state_;
    assert_dbl_eq(through(POLVIS_FILTER_LINEAR, 33.0, 1.0, 0.0, 0.0, 0.0), 0.5);
    assert_dbl_eq(through(POLVIS_FILTER_CIRCULAR_RIGHT, 0.0, 1.0, 0.0, 0.0, 0.0), 0.5);
    assert_dbl_eq(through(POLVIS_FILTER_CIRCULAR_RIGHT, 0.0, 1.0, 0.0, 0.0, 1.0), 1.0);
    assert_dbl_eq(through(POLVIS_FILTER_CIRCULAR_LEFT, 0.0, 1.0, 0.0, 0.0, 1.0), 0.0);
    assert_dbl_eq(through(POLVIS_FILTER_CIRCULAR_LEFT, 0.0, 1.0, 0.0, 0.0, -1.0), 1.0);
    /* circular light through any linear polariser: half */
    assert_dbl_eq(through(POLVIS_FILTER_LINEAR, 90.0, 1.0, 0.0, 0.0, 1.0), 0.5);
    /* no filter: S0 */
    assert_dbl_eq(through(POLVIS_FILTER_NONE, 0.0, 0.7, 0.7, 0.0, 0.0), 0.7);
}

static void bad_filter_params(void **state_)
{
    polvis_filter_params fp;
    double s[4] = { 1.0, 0.0, 0.0, 0.0 }, i = 0.0;
    (void)state_;
    polvis_filter_params_init(&fp);
    fp.filter = 8; /* 4..7 are the intensity maps of spec 1.2 (23) */
    assert_result(polvis_filter_intensity(&fp, s, &i), POLVIS_ERR_BAD_PARAM);
    polvis_filter_params_init(&fp);
    fp.angle_deg = NAN;
    assert_result(polvis_filter_intensity(&fp, s, &i), POLVIS_ERR_BAD_PARAM);
    polvis_filter_params_init(&fp);
    fp.exposure = 0.0;
    assert_result(polvis_filter_intensity(&fp, s, &i), POLVIS_ERR_BAD_PARAM);
    polvis_filter_params_init(&fp);
    fp.size = 4;
    assert_result(polvis_filter_intensity(&fp, s, &i), POLVIS_ERR_BAD_PARAM);
    assert_result(polvis_filter_intensity(NULL, s, &i), POLVIS_ERR_INVALID_ARGUMENT);
}

/* An RGB image of two pixels: (R: H, G: V, B: unpolarised) and (R: '/', G: right, B: 0). */
static void rgb_image_through_filters_is_per_channel(void **state_)
{
    static const char *const names[] = { "S0.R", "S0.G", "S0.B", "S1.R", "S1.G", "S1.B",
                                         "S2.R", "S2.G", "S2.B", "S3.R", "S3.G", "S3.B" };
    static const double v[12][2] = {
        { 1, 1 }, { 1, 1 }, { 1, 0 }, { 1, 0 }, { -1, 0 }, { 0, 0 },
        { 0, 1 }, { 0, 0 }, { 0, 0 }, { 0, 0 }, { 0, 1 }, { 0, 0 } };
    polvis_plane planes[12];
    polvis_filter_params fp;
    polvis_layout *lay = unit_layout(names);
    uint8_t rgb[6];
    size_t i;
    (void)state_;
    for (i = 0; i < 12; i++)
        planes[i] = unit_plane_f64(v[i], 2);
    polvis_filter_params_init(&fp);
    fp.filter = POLVIS_FILTER_LINEAR;
    fp.angle_deg = 0.0; /* horizontal: R passes 1, G 0, B 1/2; pixel 2: R ('/') 1/2, G 1/2, B 0 */
    assert_result(polvis_filter_render(lay, &fp, planes, 12, 2, 1, rgb, 6), POLVIS_OK);
    assert_rgb8(rgb, 255, 0, 188);
    assert_rgb8(rgb + 3, 188, 188, 0);
    fp.filter = POLVIS_FILTER_CIRCULAR_RIGHT; /* pixel 2: G (right) passes 1 */
    fp.exposure = 0.5;                        /* times k */
    assert_result(polvis_filter_render(lay, &fp, planes, 12, 2, 1, rgb, 6), POLVIS_OK);
    assert_rgb8(rgb, 137, 137, 137);
    assert_rgb8(rgb + 3, 137, 188, 0);
    fp.filter = POLVIS_FILTER_NONE; /* intensity: k S0 */
    fp.exposure = 1.0;
    assert_result(polvis_filter_render(lay, &fp, planes, 12, 2, 1, rgb, 6), POLVIS_OK);
    assert_rgb8(rgb, 255, 255, 255);
    assert_rgb8(rgb + 3, 255, 255, 0);
    polvis_layout_destroy(lay);
}

static void mono_left_handed_file_negates_s3_before_the_filter(void **state_)
{
    static const char *const names[] = { "S0", "S1", "S2", "S3" };
    static const double v[4] = { 1.0, 0.0, 0.0, 1.0 }; /* stored right, but the file says left */
    polvis_layout_params lp;
    polvis_layout *lay;
    polvis_plane planes[4];
    polvis_filter_params fp;
    uint8_t rgb[3];
    size_t i;
    (void)state_;
    polvis_layout_params_init(&lp);
    lp.handedness = "left";
    lay = unit_layout_with(&lp, names);
    for (i = 0; i < 4; i++)
        planes[i] = unit_plane_f64(&v[i], 1);
    polvis_filter_params_init(&fp);
    fp.filter = POLVIS_FILTER_CIRCULAR_LEFT;
    assert_result(polvis_filter_render(lay, &fp, planes, 4, 1, 1, rgb, 3), POLVIS_OK);
    assert_rgb8(rgb, 255, 255, 255);
    polvis_layout_destroy(lay);
}

/* ---- polvis_filter_render against the rule, pixel by pixel ---------------------------------------- */

#define DIFF_W 150u /* more than two blocks: full and partial ones */
#define DIFF_H 3u

/* count random and edge-case samples into d, and their float roundings into f (d holds the float's
 * value itself half of the time). */
static void diff_fill(double *d, float *f, size_t count)
{
    size_t i;
    for (i = 0; i < count; i++) {
        d[i] = (unit_next() % 2u) ? unit_edge_double() : unit_uniform() * 1.5 - 0.25;
        f[i] = (float)d[i];
        if (unit_next() % 2u)
            d[i] = (double)f[i]; /* the same values in both types half of the time */
    }
}

/* The code of channel c of pixel p by the rule: S of that channel (S3 negated for a left-handed
 * layout, spec 2.5), I of (16.1-16.3, 23.1), then (16.4) for RGB (I_c) or mono (1 * I / 1 = I). */
static uint8_t diff_rule(const polvis_filter_params *fp, const double *vals, size_t px, int rgb, int left,
                         size_t p, int c)
{
    double s[4], i;
    int k;
    for (k = 0; k < 4; k++)
        s[k] = vals[(size_t)(rgb ? 3 * k + c : k) * px + p];
    if (left)
        s[3] = -s[3];
    assert_result(polvis_filter_intensity(fp, s, &i), POLVIS_OK);
    return polvis_encode_srgb8(fp->exposure * i);
}

/* Every byte of got (DIFF_W x DIFF_H RGB8) against diff_rule. */
static void diff_compare(const polvis_filter_params *fp, const double *vals, size_t px, int rgb, int left,
                         const uint8_t *got, int isa)
{
    size_t p;
    int c;
    for (p = 0; p < px; p++)
        for (c = 0; c < 3; c++) {
            const uint8_t want = diff_rule(fp, vals, px, rgb, left, p, rgb ? c : 0);
            if (got[3 * p + (size_t)c] != want)
                fail_msg("%s layout rgb %d left %d filter %u: pixel %zu channel %d is %u, rule %u",
                         polvis__isa_name(isa), rgb, left, fp->filter, p, c, got[3 * p + (size_t)c], want);
        }
}

static void filter_render_equals_the_rule_per_pixel(void **state_)
{
    static const char *const rgb_names[] = { "S0.R", "S0.G", "S0.B", "S1.R", "S1.G", "S1.B",
                                             "S2.R", "S2.G", "S2.B", "S3.R", "S3.G", "S3.B" };
    static const char *const mono_names[] = UNIT_MONO_NAMES;
    static const struct { uint32_t filter; double angle, k; } cases[] = {
        { POLVIS_FILTER_NONE, 0.0, 1.0 }, { POLVIS_FILTER_LINEAR, 0.0, 1.0 }, { POLVIS_FILTER_LINEAR, 30.0, 0.3 },
        { POLVIS_FILTER_LINEAR, 135.0, 1.0 }, { POLVIS_FILTER_CIRCULAR_RIGHT, 0.0, 1.0 },
        { POLVIS_FILTER_CIRCULAR_LEFT, 0.0, 2.0 }, { POLVIS_FILTER_IMAX, 0.0, 1.0 },
        { POLVIS_FILTER_IMIN, 0.0, 1.0 }, { POLVIS_FILTER_DIFFUSE, 0.0, 0.5 }, { POLVIS_FILTER_SPECULAR, 0.0, 1.0 }
    };
    const size_t px = (size_t)DIFF_W * DIFF_H;
    static double d[12 * DIFF_W * DIFF_H];
    static float f[12 * DIFF_W * DIFF_H];
    static uint8_t got[DIFF_W * DIFF_H * 3];
    polvis_plane planes[12];
    int lay_i, type_i, rep, isa;
    size_t ci, k;
    (void)state_;
    for (rep = 0; rep < 4; rep++)
    for (lay_i = 0; lay_i < 3; lay_i++) { /* RGB; mono right-handed; mono left-handed */
        const int rgb = lay_i == 0, left = lay_i == 2, comps = rgb ? 12 : 4;
        polvis_layout_params lp;
        polvis_layout *lay;
        polvis_layout_params_init(&lp);
        lp.handedness = left ? "left" : "right";
        lay = rgb ? unit_layout_with(&lp, rgb_names) : unit_layout_with(&lp, mono_names);
        diff_fill(d, f, (size_t)comps * px);
        for (type_i = 0; type_i < 2; type_i++) {
            const double *vals = d;
            double fd[12 * DIFF_W * DIFF_H];
            if (type_i == 1)
                for (k = 0; k < (size_t)comps * px; k++)
                    fd[k] = (double)f[k];
            for (k = 0; k < (size_t)comps; k++)
                planes[k] = type_i == 0 ? unit_plane(d + k * px, sizeof(double), DIFF_W * sizeof(double),
                                                     POLVIS_SAMPLE_DOUBLE)
                                        : unit_plane(f + k * px, sizeof(float), DIFF_W * sizeof(float),
                                                     POLVIS_SAMPLE_FLOAT);
            if (type_i == 1)
                vals = fd;
            for (ci = 0; ci < sizeof cases / sizeof cases[0]; ci++) {
                polvis_filter_params fp;
                polvis_filter_params_init(&fp);
                fp.filter = cases[ci].filter;
                fp.angle_deg = cases[ci].angle;
                fp.exposure = cases[ci].k;
                for (isa = 0; isa < POLVIS__ISA_COUNT; isa++) { /* every kernel form's encoder */
                    if (!polvis__isa_available(isa))
                        continue;
                    assert_int_equal(polvis__isa_force(isa), 0);
                    memset(got, 0xa5, sizeof got);
                    assert_result(polvis_filter_render(lay, &fp, planes, (size_t)comps, DIFF_W, DIFF_H, got,
                                                       DIFF_W * 3), POLVIS_OK);
                    diff_compare(&fp, vals, px, rgb, left, got, isa);
                }
            }
        }
        polvis_layout_destroy(lay);
    }
    assert_int_equal(polvis__isa_force(-1), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(malus_law_for_linear_states),
        cmocka_unit_test(unpolarised_light_passes_half_and_circular_filters_select_handedness),
        cmocka_unit_test(bad_filter_params),
        cmocka_unit_test(rgb_image_through_filters_is_per_channel),
        cmocka_unit_test(mono_left_handed_file_negates_s3_before_the_filter),
        cmocka_unit_test(filter_render_equals_the_rule_per_pixel),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("filter", tests, NULL, NULL);
}
