/* test_render.c - the batch calls of libpolvis/polvis_render.c: polvis_render over strided planes
 * (positive, negative and zero strides, padded rows, output strides), planes of unused channels, the
 * sanity counts (10.2), render = reduce + shade, the exposure sums and the auto exposure (9.5), the
 * exposure of the grey base (9.4), and polvis_shade_many: its checks, and its bytes = those of separate
 * polvis_shade calls in every kernel form (random and edge records of unit_random.h). The sample types
 * and the reductions are in test_reduce.c.
 *
 * Most images use the DOP mode, stand-alone, on pixels whose DOP is 0, 0.25, 0.5, 0.75 or 1, with codes
 * worked out by hand (unit_dop_code in unit_helpers.h). */
#include <float.h>

#include "unit_random.h"

static const char *const mono_names[] = UNIT_MONO_NAMES;
static const char *const mitsuba_names[] = UNIT_MITSUBA_NAMES;

static const double quarter[5] = {0.0, 0.25, 0.5, 0.75, 1.0};

/* ---- strides ------------------------------------------------------------------------------------ */

#define W 4
#define H 3

static void interleaved_planes_with_positive_strides_render_in_place(void **state)
{
    /* one buffer, 4 doubles per pixel (S0 S1 S2 S3), like an interleaved framebuffer */
    double px[H][W][4];
    double want[H * W];
    uint8_t rgb[H * W * 3];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    int x, y, k;
    (void)state;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            want[y * W + x] = quarter[(x + 2 * y) % 5];
            px[y][x][0] = 2.0;
            px[y][x][1] = 2.0 * want[y * W + x];
            px[y][x][2] = 0.0;
            px[y][x][3] = 0.0;
        }
    for (k = 0; k < 4; k++)
        planes[k] = unit_plane(&px[0][0][k], 4 * sizeof(double), W * 4 * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    unit_render_dop(l, planes, 4, W, H, rgb, 3 * W);
    assert_dop_image(rgb, 3 * W, W, H, want);
    polvis_layout_destroy(l);
}

static void planar_rows_with_padding_are_read_by_y_stride(void **state)
{
    enum { PAD = 3 };
    double s0[H][W + PAD], s1[H][W + PAD], zero[H][W + PAD];
    double want[H * W];
    uint8_t rgb[H * W * 3];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    int x, y;
    (void)state;
    for (y = 0; y < H; y++)
        for (x = 0; x < W + PAD; x++) {
            s0[y][x] = x < W ? 4.0 : NAN; /* padding would show as NaN -> black */
            want[y * W + (x < W ? x : 0)] = x < W ? quarter[(3 * x + y) % 5] : want[y * W];
            s1[y][x] = x < W ? 4.0 * quarter[(3 * x + y) % 5] : NAN;
            zero[y][x] = 0.0;
        }
    planes[0] = unit_plane(s0, sizeof(double), (W + PAD) * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(s1, sizeof(double), (W + PAD) * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(zero, sizeof(double), (W + PAD) * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, W, H, rgb, 3 * W);
    assert_dop_image(rgb, 3 * W, W, H, want);
    polvis_layout_destroy(l);
}

static void negative_y_stride_reads_a_bottom_up_image(void **state)
{
    /* memory row m holds image row H-1-m; data points at the image's row 0 (memory's last row) */
    double s0[H][W], s1[H][W], zero[H][W];
    double want[H * W];
    uint8_t rgb[H * W * 3];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    int x, y;
    (void)state;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            want[y * W + x] = quarter[(x + y * W) % 5];
            s0[H - 1 - y][x] = 1.0;
            s1[H - 1 - y][x] = want[y * W + x];
            zero[y][x] = 0.0;
        }
    planes[0] = unit_plane(&s0[H - 1][0], sizeof(double), -(ptrdiff_t)(W * sizeof(double)), POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(&s1[H - 1][0], sizeof(double), -(ptrdiff_t)(W * sizeof(double)), POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(zero, sizeof(double), W * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, W, H, rgb, 3 * W);
    assert_dop_image(rgb, 3 * W, W, H, want);
    polvis_layout_destroy(l);
}

static void negative_x_stride_reads_a_mirrored_row(void **state)
{
    double s0[H][W], s1[H][W], zero[H][W];
    double want[H * W];
    uint8_t rgb[H * W * 3];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    int x, y;
    (void)state;
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            want[y * W + x] = quarter[(2 * x + y) % 5];
            s0[y][W - 1 - x] = 1.0;
            s1[y][W - 1 - x] = want[y * W + x];
            zero[y][x] = 0.0;
        }
    planes[0] = unit_plane(&s0[0][W - 1], -(ptrdiff_t)sizeof(double), W * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(&s1[0][W - 1], -(ptrdiff_t)sizeof(double), W * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(zero, sizeof(double), W * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, W, H, rgb, 3 * W);
    assert_dop_image(rgb, 3 * W, W, H, want);
    polvis_layout_destroy(l);
}

static void zero_x_stride_broadcasts_one_value_per_row(void **state)
{
    /* S0 = 2 on row 0, 4 on row 1 (one double per row); S1 per pixel; S2 = S3 = one shared 0 */
    static const double s0[2] = {2.0, 4.0};
    static const double s1[2][4] = {{0.0, 0.5, 1.0, 2.0}, {1.0, 2.0, 3.0, 4.0}};
    static const double want[8] = {0.0, 0.25, 0.5, 1.0, 0.25, 0.5, 0.75, 1.0};
    static const double zero = 0.0;
    uint8_t rgb[8 * 3];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    (void)state;
    planes[0] = unit_plane(s0, 0, sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(s1, sizeof(double), 4 * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE); /* one sample for the whole image */
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, 4, 2, rgb, 12);
    assert_dop_image(rgb, 12, 4, 2, want);
    polvis_layout_destroy(l);
}

static void zero_y_stride_repeats_the_first_row(void **state)
{
    static const double s0[4] = {1.0, 1.0, 1.0, 1.0};
    static const double s1[4] = {1.0, 0.75, 0.5, 0.25};
    static const double want[12] = {1.0, 0.75, 0.5, 0.25, 1.0, 0.75, 0.5, 0.25, 1.0, 0.75, 0.5, 0.25};
    static const double zero = 0.0;
    uint8_t rgb[12 * 3];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    (void)state;
    planes[0] = unit_plane(s0, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(s1, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, 4, 3, rgb, 12);
    assert_dop_image(rgb, 12, 4, 3, want);
    polvis_layout_destroy(l);
}

static void output_rows_longer_than_the_pixels_keep_their_padding(void **state)
{
    enum { STRIDE = 3 * 4 + 5 };
    static const double s0[4] = {1.0, 1.0, 1.0, 1.0};
    static const double s1[4] = {0.25, 0.5, 0.75, 1.0};
    static const double want[8] = {0.25, 0.5, 0.75, 1.0, 0.25, 0.5, 0.75, 1.0};
    static const double zero = 0.0;
    uint8_t rgb[2 * STRIDE + 7];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    int r, i;
    (void)state;
    memset(rgb, 0xAA, sizeof rgb);
    planes[0] = unit_plane(s0, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(s1, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, 4, 2, rgb, STRIDE);
    assert_dop_image(rgb, STRIDE, 4, 2, want);
    for (r = 0; r < 2; r++)
        for (i = 12; i < STRIDE; i++)
            assert_int_equal(rgb[r * STRIDE + i], 0xAA);
    for (i = 2 * STRIDE; i < (int)sizeof rgb; i++)
        assert_int_equal(rgb[i], 0xAA);
    polvis_layout_destroy(l);
}

/* ---- unused planes, counts --------------------------------------------------------------------- */

static void planes_of_unused_channels_may_be_null(void **state)
{
    /* every Stokes channel (1, 0.5, 0, 0): mean DOP 0.5 -> 188; R, G, B, A planes NULL */
    static const double one = 1.0, half = 0.5, zero = 0.0;
    static const double want[2] = {0.5, 0.5};
    polvis_plane planes[16];
    uint8_t rgb[6];
    polvis_layout *l = unit_layout(mitsuba_names);
    int i;
    (void)state;
    for (i = 0; i < 4; i++)
        planes[i] = unit_plane(NULL, 0, 0, POLVIS_SAMPLE_FLOAT);
    for (i = 4; i < 7; i++)
        planes[i] = unit_plane(&one, 0, 0, POLVIS_SAMPLE_DOUBLE);
    for (i = 7; i < 10; i++)
        planes[i] = unit_plane(&half, 0, 0, POLVIS_SAMPLE_DOUBLE);
    for (i = 10; i < 16; i++)
        planes[i] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE);
    unit_render_dop(l, planes, 16, 2, 1, rgb, 6);
    assert_dop_image(rgb, 6, 2, 1, want);
    polvis_layout_destroy(l);
}

static void sanity_counts_accumulate_over_calls(void **state)
{
    /* pixels: clean (1,0), DOP (1,2), negative (-1,0), non-finite (NaN,0) */
    const double s0[4] = {1.0, 1.0, -1.0, NAN};
    static const double s1[4] = {0.0, 2.0, 0.0, 0.0};
    static const double zero = 0.0;
    polvis_plane planes[4];
    polvis_sanity_counts counts = unit_sanity_counts();
    polvis_render_params p = unit_render_params(POLVIS_MODE_DOP, POLVIS_OVERLAY_NONE, 1.0);
    uint8_t rgb[12], causes[4];
    double red[4 * POLVIS_REDUCED_STRIDE];
    polvis_layout *l = unit_layout(mono_names);
    (void)state;
    counts.count[0] = 5;
    planes[0] = unit_plane(s0, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(s1, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    /* render counts whatever the mode */
    assert_result(polvis_render(l, &p, planes, 4, 4, 1, rgb, 12, &counts), POLVIS_OK);
    assert_int_equal(counts.count[0], 6);
    assert_int_equal(counts.count[1], 1);
    assert_int_equal(counts.count[2], 0);
    assert_int_equal(counts.count[3], 1);
    assert_int_equal(counts.count[4], 1);
    p.mode = POLVIS_MODE_SANITY;
    assert_result(polvis_render(l, &p, planes, 4, 4, 1, rgb, 12, &counts), POLVIS_OK);
    assert_int_equal(counts.count[0], 7);
    assert_int_equal(counts.count[1], 2);
    assert_int_equal(counts.count[3], 2);
    assert_int_equal(counts.count[4], 2);
    /* sanity flags: clean black, magenta, yellow, red */
    assert_rgb8(rgb + 0, 0, 0, 0);
    assert_rgb8(rgb + 3, 255, 0, 255);
    assert_rgb8(rgb + 6, 255, 255, 0);
    assert_rgb8(rgb + 9, 255, 0, 0);
    /* shade adds when causes are given, whatever the mode */
    assert_result(polvis_reduce(l, planes, 4, 4, 1, red, causes), POLVIS_OK);
    p.mode = POLVIS_MODE_TOP;
    assert_result(polvis_shade(&p, red, causes, 4, 1, rgb, 12, &counts), POLVIS_OK);
    assert_int_equal(counts.count[0], 8);
    assert_int_equal(counts.count[4], 3);
    /* and adds nothing without causes */
    assert_result(polvis_shade(&p, red, NULL, 4, 1, rgb, 12, &counts), POLVIS_OK);
    assert_int_equal(counts.count[0], 8);
    assert_int_equal(counts.count[1], 3);
    polvis_layout_destroy(l);
}

/* ---- render = reduce + shade --------------------------------------------------------------------- */

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static void render_equals_reduce_then_shade(void **state)
{
    enum { RW = 37, RH = 11 };
    static float data[16][RH][RW];
    polvis_plane planes[16];
    polvis_layout *l = unit_layout(mitsuba_names);
    static double red[RW * RH * POLVIS_REDUCED_STRIDE];
    static uint8_t causes[RW * RH], a[RW * RH * 3], b[RW * RH * 3];
    uint32_t seed = 12345u, mode, ov;
    int c, x, y;
    (void)state;
    for (c = 0; c < 16; c++)
        for (y = 0; y < RH; y++)
            for (x = 0; x < RW; x++) {
                double u = (double)(lcg(&seed) % 20001u) / 10000.0 - 1.0; /* [-1, 1] */
                data[c][y][x] = (float)(c >= 4 && c < 7 ? fabs(u) * 2.0 : u);
            }
    data[5][3][4] = NAN;  /* a non-finite channel */
    data[6][5][6] = -1.0f; /* a negative channel */
    for (c = 0; c < 16; c++)
        planes[c] = unit_plane(data[c], sizeof(float), RW * sizeof(float), POLVIS_SAMPLE_FLOAT);
    assert_result(polvis_reduce(l, planes, 16, RW, RH, red, causes), POLVIS_OK);
    for (mode = 1; mode <= 5; mode++)
        for (ov = 0; ov < 3; ov++) {
            polvis_render_params p = unit_render_params(mode, ov, 0.7);
            polvis_sanity_counts ca, cb;
            polvis_sanity_counts_init(&ca);
            polvis_sanity_counts_init(&cb);
            assert_result(polvis_render(l, &p, planes, 16, RW, RH, a, 3 * RW, &ca), POLVIS_OK);
            assert_result(polvis_shade(&p, red, causes, RW, RH, b, 3 * RW, &cb), POLVIS_OK);
            assert_memory_equal(a, b, sizeof a);
            assert_memory_equal(&ca, &cb, sizeof ca);
        }
    polvis_layout_destroy(l);
}

/* ---- exposure ------------------------------------------------------------------------------------ */

static void auto_exposure_of_y_half_and_two_is_0_18(void **state)
{
    /* ln 0.5 + ln 2 = 0: geometric mean 1, k = 0.18 / exp(0) = 0.18. Y = 0, -1, NaN, Inf, -0 are not
     * counted. */
    const double rec[7 * POLVIS_REDUCED_STRIDE] = {
        0, 0, 0, 0, 0.5,   0, 0, 0, 0, 0.0,       0, 0, 0, 0, -1.0,    0, 0, 0, 0, NAN,
        0, 0, 0, 0, 2.0,   0, 0, 0, 0, INFINITY,  0, 0, 0, 0, -0.0};
    polvis_exposure_sum s = unit_exposure_sum();
    double k = -1.0;
    (void)state;
    assert_result(polvis_exposure_add_reduced(&s, rec, 7), POLVIS_OK);
    assert_int_equal(s.count, 2);
    assert_dbl_eq(s.log_sum, 0.0);
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_eq(k, 0.18);
    /* a second batch adds to the same sum */
    assert_result(polvis_exposure_add_reduced(&s, rec, 7), POLVIS_OK);
    assert_int_equal(s.count, 4);
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_eq(k, 0.18);
}

static void auto_exposure_without_positive_pixels_is_one(void **state)
{
    const double rec[2 * POLVIS_REDUCED_STRIDE] = {1, 0, 0, 0, 0.0, 1, 0, 0, 0, NAN};
    polvis_exposure_sum s = unit_exposure_sum();
    double k = -1.0;
    (void)state;
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_eq(k, 1.0);
    assert_result(polvis_exposure_add_reduced(&s, rec, 2), POLVIS_OK);
    assert_int_equal(s.count, 0);
    k = -1.0;
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_eq(k, 1.0);
}

static void auto_exposure_uses_the_geometric_mean(void **state)
{
    /* Y = 1, 4, 16: geometric mean 4, k = 0.18 / 4 = 0.045 */
    const double rec[3 * POLVIS_REDUCED_STRIDE] = {9, 0, 0, 0, 1.0, 9, 0, 0, 0, 4.0, 9, 0, 0, 0, 16.0};
    polvis_exposure_sum s = unit_exposure_sum();
    double k = -1.0;
    (void)state;
    assert_result(polvis_exposure_add_reduced(&s, rec, 3), POLVIS_OK);
    assert_dbl_near(s.log_sum, 6.0 * log(2.0), BINARY64_SUM_TOL);
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_near(k, 0.045, BINARY64_SUM_TOL);
}

static void auto_exposure_from_planes_reads_the_grey(void **state)
{
    /* mono: Y = S0 = 0.5, 2, -1, 0 (2x2, with a negative y stride for good measure) */
    const double s0[2][2] = {{-1.0, 0.0}, {0.5, 2.0}}; /* memory rows; image row 0 = memory row 1 */
    static const double zero = 0.0;
    polvis_plane planes[4];
    polvis_exposure_sum s = unit_exposure_sum();
    double k = -1.0;
    polvis_layout *l = unit_layout(mono_names);
    (void)state;
    planes[0] = unit_plane(&s0[1][0], sizeof(double), -(ptrdiff_t)(2 * sizeof(double)), POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE);
    planes[2] = planes[1];
    planes[3] = planes[1];
    assert_result(polvis_exposure_add(&s, l, planes, 4, 2, 2), POLVIS_OK);
    assert_int_equal(s.count, 2);
    assert_dbl_eq(s.log_sum, 0.0);
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_eq(k, 0.18);
    polvis_layout_destroy(l);
}

static void auto_exposure_that_overflows_is_dbl_max(void **state)
{
    /* geometric mean e^-800 (about 1e-348): 0.18 / exp(-800) = 0.18 / 0 = Inf -> DBL_MAX */
    polvis_exposure_sum s = unit_exposure_sum();
    double k = -1.0;
    (void)state;
    s.log_sum = -1600.0;
    s.count = 2;
    assert_result(polvis_exposure_finish(&s, &k), POLVIS_OK);
    assert_dbl_eq(k, DBL_MAX);
}

static void negative_output_stride_writes_rows_bottom_up(void **state)
{
    static const double s0[2] = {1.0, 1.0};
    static const double s1[2][2] = {{0.25, 0.5}, {0.75, 1.0}};
    static const double zero = 0.0;
    static const double want_mem[4] = {0.75, 1.0, 0.25, 0.5}; /* memory rows: image row 1 first */
    uint8_t rgb[12];
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    (void)state;
    planes[0] = unit_plane(s0, sizeof(double), 0, POLVIS_SAMPLE_DOUBLE);
    planes[1] = unit_plane(s1, sizeof(double), 2 * sizeof(double), POLVIS_SAMPLE_DOUBLE);
    planes[2] = unit_plane(&zero, 0, 0, POLVIS_SAMPLE_DOUBLE);
    planes[3] = planes[2];
    unit_render_dop(l, planes, 4, 2, 2, rgb + 6, -6);
    assert_dop_image(rgb, 6, 2, 2, want_mem);
    polvis_layout_destroy(l);
}


static void exposure_scales_the_grey_before_clamping(void **state)
{
    /* unpolarised Y = 0.125 under direct overlay: k = 1 -> 99; k = 4 -> 0.5 -> 188; k = 16 -> 1 */
    static const double v[4] = {0.125, 0.0, 0.0, 0.0};
    polvis_plane planes[4];
    polvis_layout *l = unit_layout(mono_names);
    polvis_render_params rp;
    uint8_t rgb[3];
    int i;
    (void)state;
    for (i = 0; i < 4; i++)
        planes[i] = unit_plane(&v[i], 0, 0, POLVIS_SAMPLE_DOUBLE);
    rp = unit_render_params(POLVIS_MODE_PLANE, POLVIS_OVERLAY_DIRECT, 1.0);
    assert_result(polvis_render(l, &rp, planes, 4, 1, 1, rgb, 3, NULL), POLVIS_OK);
    assert_rgb8(rgb, 99, 99, 99);
    rp.exposure = 4.0;
    assert_result(polvis_render(l, &rp, planes, 4, 1, 1, rgb, 3, NULL), POLVIS_OK);
    assert_rgb8(rgb, 188, 188, 188);
    rp.exposure = 16.0;
    rp.overlay = POLVIS_OVERLAY_LUMINANCE;
    assert_result(polvis_render(l, &rp, planes, 4, 1, 1, rgb, 3, NULL), POLVIS_OK);
    assert_rgb8(rgb, 255, 255, 255);
    polvis_layout_destroy(l);
}


/* ---- polvis_shade_many ------------------------------------------------------------------------ */

#define NOUT 32 /* outputs of shade_many_equals_separate_shades */

static void shade_many_equals_separate_shades(void **state)
{
    const uint32_t width = 77u, rows = 61u;
    const size_t px = (size_t)width * rows;
    double *rec = malloc(px * POLVIS_REDUCED_STRIDE * sizeof *rec);
    uint8_t *causes = malloc(px), *many = malloc(px * 3 * NOUT), *one = malloc(px * 3);
    polvis_render_params rp[NOUT];
    polvis_shade_output out[NOUT];
    const polvis_shade_output *outp[NOUT];
    polvis_sanity_counts counts = unit_sanity_counts(), want_counts = unit_sanity_counts();
    size_t p;
    int j, isa;
    (void)state;
    assert_non_null(rec);
    assert_non_null(causes);
    assert_non_null(many);
    assert_non_null(one);
    for (p = 0; p < px; p++) {
        unit_edge_record(rec + p * POLVIS_REDUCED_STRIDE);
        causes[p] = (uint8_t)(unit_next() % POLVIS_SANITY_CAUSE_COUNT);
    }
    /* the 30 mode/overlay pairs and two more with other exposures: NOUT > the 16 done per pass; the
     * AoLP outputs change wheel from one output to the next (the wheel colour a block keeps must
     * follow), the S1 ones are raw */
    for (j = 0; j < NOUT; j++) {
        rp[j] = unit_render_params((uint32_t)(j % 30) / 3u + 1u, (uint32_t)(j % 30) % 3u,
                                   j < 30 ? 1.0 : 0.25 * j);
        rp[j].wheel = j % 2 ? POLVIS_WHEEL_HSV : POLVIS_WHEEL_CYCLIC;
        rp[j].flags = rp[j].mode == POLVIS_MODE_S1 ? POLVIS_RENDER_RAW : 0u;
        polvis_shade_output_init(&out[j]);
        out[j].params = &rp[j];
        /* output 3 bottom-up (negative stride) */
        out[j].rgb_stride = (ptrdiff_t)width * 3;
        out[j].rgb8 = many + (size_t)j * px * 3;
        if (j == 3) {
            out[j].rgb8 += (rows - 1u) * (size_t)width * 3;
            out[j].rgb_stride = -(ptrdiff_t)width * 3;
        }
        outp[j] = &out[j];
    }
    for (isa = 0; isa < POLVIS__ISA_COUNT; isa++) {
        if (!polvis__isa_available(isa))
            continue;
        assert_int_equal(polvis__isa_force(isa), 0);
        memset(many, 0x33, px * 3 * NOUT);
        assert_result(polvis_shade_many(outp, NOUT, rec, causes, width, rows, &counts), POLVIS_OK);
        for (j = 0; j < NOUT; j++) {
            memset(one, 0x44, px * 3);
            assert_result(polvis_shade(&rp[j], rec, causes, width, rows,
                                       j == 3 ? one + (rows - 1u) * (size_t)width * 3 : one,
                                       out[j].rgb_stride, j == 0 ? &want_counts : NULL),
                          POLVIS_OK);
            assert_memory_equal(many + (size_t)j * px * 3, one, px * 3);
        }
        /* the causes are added once per call */
        assert_memory_equal(counts.count, want_counts.count, sizeof counts.count);
    }
    assert_int_equal(polvis__isa_force(-1), 0);
    free(rec);
    free(causes);
    free(many);
    free(one);
}

static void shade_many_checks_every_output_first(void **state)
{
    double rec[2 * POLVIS_REDUCED_STRIDE] = { 1.0, 0.5, 0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 0.2 };
    uint8_t causes[2] = { 0, 0 }, bad_cause[2] = { 0, 7 };
    uint8_t rgb_a[6], rgb_b[6], untouched[6];
    polvis_render_params good = unit_render_params(POLVIS_MODE_DOP, POLVIS_OVERLAY_NONE, 1.0);
    polvis_render_params bad = good, sanity = unit_render_params(POLVIS_MODE_SANITY, POLVIS_OVERLAY_NONE, 1.0);
    polvis_shade_output a, b;
    const polvis_shade_output *two[2] = { &a, &b }, *with_null[2] = { &a, NULL };
    polvis_sanity_counts counts = unit_sanity_counts();
    (void)state;
    bad.exposure = -1.0;
    polvis_shade_output_init(&a);
    polvis_shade_output_init(&b);
    assert_int_equal(a.size, sizeof a);
    assert_null(a.params);
    assert_null(a.rgb8);
    assert_int_equal(a.rgb_stride, 0);
    assert_result(polvis_shade_output_init_size(&a, POLVIS_SHADE_OUTPUT_V1_SIZE - 1), POLVIS_ERR_BAD_PARAM);
    assert_result(polvis_shade_output_init_size(NULL, sizeof a), POLVIS_ERR_INVALID_ARGUMENT);
    a.params = &good;
    a.rgb8 = rgb_a;
    a.rgb_stride = 6;
    b.params = &bad;
    b.rgb8 = rgb_b;
    b.rgb_stride = 6;
    memset(rgb_a, 0x77, sizeof rgb_a);
    memset(untouched, 0x77, sizeof untouched);
    /* the second output is bad: the first is not written either */
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_BAD_PARAM);
    assert_memory_equal(rgb_a, untouched, 6);
    b.params = &sanity;
    assert_result(polvis_shade_many(two, 2, rec, NULL, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    assert_result(polvis_shade_many(two, 2, rec, bad_cause, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    b.reserved = 1;
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_BAD_PARAM);
    b.reserved = 0;
    b.size = (uint32_t)sizeof b + 8u;
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_BAD_PARAM);
    b.size = (uint32_t)sizeof b;
    b.rgb8 = NULL;
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    b.rgb8 = rgb_b;
    b.params = NULL;
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    b.params = &sanity;
    assert_result(polvis_shade_many(with_null, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    assert_result(polvis_shade_many(NULL, 2, rec, causes, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    assert_result(polvis_shade_many(two, 0, rec, causes, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    assert_result(polvis_shade_many(two, 2, NULL, causes, 2, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    assert_result(polvis_shade_many(two, 2, rec, causes, 0, 1, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    counts.size = 1;
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, &counts), POLVIS_ERR_BAD_PARAM);
    assert_memory_equal(rgb_a, untouched, 6);
    counts = unit_sanity_counts();
    /* both good: (1, 0.5, 0, 0) -> DOP 0.5 red = 188; (1, 0, 0, 0) -> black; sanity clean -> black */
    assert_result(polvis_shade_many(two, 2, rec, causes, 2, 1, &counts), POLVIS_OK);
    assert_rgb8(rgb_a, 188, 0, 0);
    assert_rgb8(rgb_a + 3, 0, 0, 0);
    assert_rgb8(rgb_b, 0, 0, 0);
    assert_true(counts.count[POLVIS_SANITY_CLEAN] == 2u);
}


/* Spec 1.2, 24.1 and 24.3: with a noise floor the CLEAN and DOP pixels under it are counted as DARK (in
 * counts.dark), the others keep their cause; a counts struct without `dark` is refused (BAD_PARAM). */
static void noise_floor_counts_dark_pixels(void **state)
{
    /* S0 0.02 clean, 0.02 with DOP 1.5 (cause DOP), -1 (NEGATIVE), 1 (clean, above the floor) */
    double rec[4 * POLVIS_REDUCED_STRIDE] = { 0.02, 0.01, 0, 0, 0.5, 0.02, 0.03, 0, 0, 0.5,
                                              -1, 0, 0, 0, 0.5, 1, 0.5, 0, 0, 0.5 };
    uint8_t causes[4], rgb[12], copy[4];
    polvis_render_params p;
    polvis_sanity_counts counts;
    int i;
    (void)state;
    for (i = 0; i < 4; i++)
        causes[i] = (uint8_t)polvis_sanity_cause(rec + i * POLVIS_REDUCED_STRIDE);
    assert_int_equal(causes[1], POLVIS_SANITY_DOP);
    polvis_render_params_init(&p);
    p.mode = POLVIS_MODE_SANITY;
    p.min_s0 = 0.05;
    polvis_sanity_counts_init(&counts);
    assert_result(polvis_shade(&p, rec, causes, 4, 1, rgb, 12, &counts), POLVIS_OK);
    assert_int_equal(counts.dark, 2);
    assert_int_equal(counts.count[POLVIS_SANITY_CLEAN], 1);
    assert_int_equal(counts.count[POLVIS_SANITY_S0_NEGATIVE], 1);
    assert_int_equal(counts.count[POLVIS_SANITY_DOP], 0);
    assert_true(rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 255 && rgb[3] == 0 && rgb[5] == 255); /* blue */
    assert_true(rgb[6] == 255 && rgb[7] == 255 && rgb[8] == 0); /* NEGATIVE stays yellow */
    counts.size = POLVIS_SANITY_COUNTS_V1_SIZE;
    assert_result(polvis_shade(&p, rec, causes, 4, 1, rgb, 12, &counts), POLVIS_ERR_BAD_PARAM);
    p.min_s0 = 0.0; /* off: a V1 struct is fine, and nothing is dark */
    assert_result(polvis_shade(&p, rec, causes, 4, 1, rgb, 12, &counts), POLVIS_OK);
    assert_int_equal(counts.count[POLVIS_SANITY_DOP], 1);
    memcpy(copy, causes, sizeof copy);
    assert_result(polvis_dark_causes(0.05, rec, 4, copy), POLVIS_OK);
    assert_true(copy[0] == POLVIS_SANITY_DARK && copy[1] == POLVIS_SANITY_DARK
                && copy[2] == POLVIS_SANITY_S0_NEGATIVE && copy[3] == POLVIS_SANITY_CLEAN);
    assert_result(polvis_dark_causes(NAN, rec, 4, copy), POLVIS_ERR_BAD_PARAM);
    assert_result(polvis_dark_causes(-1.0, rec, 4, copy), POLVIS_ERR_BAD_PARAM);
    p.min_s0 = -1.0;
    assert_result(polvis_render_params_check(&p), POLVIS_ERR_BAD_PARAM);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(interleaved_planes_with_positive_strides_render_in_place),
        cmocka_unit_test(planar_rows_with_padding_are_read_by_y_stride),
        cmocka_unit_test(negative_y_stride_reads_a_bottom_up_image),
        cmocka_unit_test(negative_x_stride_reads_a_mirrored_row),
        cmocka_unit_test(zero_x_stride_broadcasts_one_value_per_row),
        cmocka_unit_test(zero_y_stride_repeats_the_first_row),
        cmocka_unit_test(output_rows_longer_than_the_pixels_keep_their_padding),
        cmocka_unit_test(planes_of_unused_channels_may_be_null),
        cmocka_unit_test(sanity_counts_accumulate_over_calls),
        cmocka_unit_test(render_equals_reduce_then_shade),
        cmocka_unit_test(auto_exposure_of_y_half_and_two_is_0_18),
        cmocka_unit_test(auto_exposure_without_positive_pixels_is_one),
        cmocka_unit_test(auto_exposure_uses_the_geometric_mean),
        cmocka_unit_test(auto_exposure_from_planes_reads_the_grey),
        cmocka_unit_test(auto_exposure_that_overflows_is_dbl_max),
        cmocka_unit_test(negative_output_stride_writes_rows_bottom_up),
        cmocka_unit_test(exposure_scales_the_grey_before_clamping),
        cmocka_unit_test(shade_many_equals_separate_shades),
        cmocka_unit_test(shade_many_checks_every_output_first),
        cmocka_unit_test(noise_floor_counts_dark_pixels),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("render", tests, NULL, NULL);
}
