/* test_filter.c - spec 1.1: the polariser simulation and intensity image of libpolvis/polvis_filter.c
 * (spec 16, polvis_filter_intensity, polvis_filter_render). The Stokes component plots (spec 17) are
 * mode colours, in test_pixel.c. Expected values are physics (Malus's law for an ideal polariser: a fully polarised beam at
 * angle psi through a polariser at theta passes cos^2(theta - psi); half of unpolarised light passes)
 * or hand-computed codes of spec 11.1 (0.5 -> 188, 0.25 -> 137, 1 -> 255). polvis_filter_render against
 * the rule pixel by pixel, in every kernel form, on random and edge-case samples: test_filter_render.c. */
#include "unit_helpers.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(malus_law_for_linear_states),
        cmocka_unit_test(unpolarised_light_passes_half_and_circular_filters_select_handedness),
        cmocka_unit_test(bad_filter_params),
        cmocka_unit_test(rgb_image_through_filters_is_per_channel),
        cmocka_unit_test(mono_left_handed_file_negates_s3_before_the_filter),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("filter", tests, NULL, NULL);
}
