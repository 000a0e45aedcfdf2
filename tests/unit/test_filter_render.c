/* test_filter_render.c - polvis_filter_render (libpolvis/polvis_filter.c, whose per-channel kernel is
 * polvis_filtkern.h) against the rule, pixel by pixel, in every kernel form the CPU has (scalar, SSE2,
 * AVX2, forced with polvis__isa_force). The rule is written here from spec 16.4-16.6: the intensity
 * I_i of each channel by polvis_filter_intensity (public, one Stokes vector: the formulas of 16.1-16.3
 * and 23.1, checked against physics in test_filter.c) from the samples read here (absent components 0,
 * S3 negated for a left-handed file, spec 2.5), the layout's combination (RGB per channel; XYZ through
 * the matrix of 16.5, transcribed here; spectral X, Y, Z of 16.6 with the CIE functions and the cell
 * widths of 4.4, or the grey of Delta weights outside 360..830 nm; mono and generic grey), then
 * polvis_encode_srgb8 (k * v). Every filter (linear at multiples of 45 degrees and between them, both
 * circular filters, Imax, Imin, diffuse, specular, none), every layout kind, both handednesses, absent
 * components, half/float/double samples in mixed strided planes, widths of whole blocks, partial
 * blocks and partial vectors, random and edge values (NaN, infinities, negative, zeros, huge). */
#include "unit_random.h"
#include "polvis_filtkern.h"

#define FR_H 3u
#define FR_MAXW 150u /* two whole blocks of 64 and 22 pixels */
#define FR_MAXP 20   /* planes of the largest layout */

/* The planes of one case and their samples (types and strides drawn at random). */
typedef struct fr_img {
    polvis_plane planes[FR_MAXP];
    unsigned char *data[FR_MAXP];
    size_t count;
} fr_img;

/* IEEE binary16 bits as a double, from the format's definition. */
static double fr_half(uint16_t h)
{
    const int e = (h >> 10) & 31, m = h & 1023;
    const double s = (h & 0x8000u) ? -1.0 : 1.0;
    if (e == 31)
        return m != 0 ? NAN : s * INFINITY;
    if (e == 0)
        return s * ldexp((double)m, -24);
    return s * ldexp(1024.0 + (double)m, e - 25);
}

/* A value: ordinary in [-0.25, 1.25) half of the time, else an edge case of unit_edge_double. */
static double fr_value(void)
{
    return (unit_next() % 2u) ? unit_edge_double() : unit_uniform() * 1.5 - 0.25;
}

/* A half: random bits (NaN, infinities, subnormals, zeros) an eighth of the time, else sign, an exponent
 * of 2^-6 .. 2^1 and a random mantissa. */
static uint16_t fr_half_bits(void)
{
    const uint64_t r = unit_next();
    if (r % 8u == 0u)
        return (uint16_t)(r >> 16);
    return (uint16_t)(((r >> 8) & 1u) << 15 | (uint16_t)(9u + (r >> 9) % 8u) << 10
                      | (uint16_t)((r >> 20) & 1023u));
}

/* count planes of width w and FR_H rows: each of a random type (half, float, double), x stride one to
 * three samples, rows padded. */
static void fr_make(fr_img *img, size_t count, uint32_t w)
{
    static const uint32_t types[3] = { POLVIS_SAMPLE_HALF, POLVIS_SAMPLE_FLOAT, POLVIS_SAMPLE_DOUBLE };
    static const size_t sizes[3] = { 2, 4, 8 };
    size_t k, x, y;
    img->count = count;
    for (k = 0; k < count; k++) {
        const int t = (int)(unit_next() % 3u);
        const size_t xs = sizes[t] * (1u + unit_next() % 3u), ys = xs * w + 8u * (unit_next() % 3u);
        unsigned char *d = malloc(ys * FR_H);
        assert_non_null(d);
        memset(d, 0x7f, ys * FR_H);
        for (y = 0; y < FR_H; y++)
            for (x = 0; x < w; x++) {
                unsigned char *s = d + y * ys + x * xs;
                const double v = fr_value();
                const float f = (float)v;
                const uint16_t h = fr_half_bits();
                if (t == 0)
                    memcpy(s, &h, sizeof h);
                else if (t == 1)
                    memcpy(s, &f, sizeof f);
                else
                    memcpy(s, &v, sizeof v);
            }
        img->data[k] = d;
        img->planes[k] = unit_plane(d, (ptrdiff_t)xs, (ptrdiff_t)ys, types[t]);
    }
}

static void fr_free(fr_img *img)
{
    size_t k;
    for (k = 0; k < img->count; k++)
        free(img->data[k]);
}

/* Sample (x, y) of plane pl, exactly as binary64 (spec 2.3). */
static double fr_sample(const polvis_plane *pl, uint32_t x, uint32_t y)
{
    const unsigned char *s = (const unsigned char *)pl->data + (ptrdiff_t)y * pl->y_stride
                             + (ptrdiff_t)x * pl->x_stride;
    uint16_t h;
    float f;
    double d;
    switch (pl->type) {
    case POLVIS_SAMPLE_HALF: memcpy(&h, s, sizeof h); return fr_half(h);
    case POLVIS_SAMPLE_FLOAT: memcpy(&f, s, sizeof f); return (double)f;
    default: memcpy(&d, s, sizeof d); return d;
    }
}

/* I_i of channel i at (x, y): its Stokes vector (absent components 0, S3 with the handedness sign of
 * spec 2.5) through the filter. */
static double fr_intensity(const polvis_layout *lay, const fr_img *img, const polvis_filter_params *fp,
                           uint32_t i, uint32_t x, uint32_t y)
{
    double s[4], t = -1.0;
    uint32_t k;
    for (k = 0; k < 4; k++) {
        const int32_t idx = polvis_layout_input_index(lay, k, i);
        s[k] = idx >= 0 ? fr_sample(&img->planes[idx], x, y) : 0.0;
    }
    if (polvis_layout_handedness(lay) < 0 && polvis_layout_input_index(lay, 3, i) >= 0)
        s[3] = -s[3];
    assert_result(polvis_filter_intensity(fp, s, &t), POLVIS_OK);
    return t;
}

/* Delta_i of spec 4.4 from the wavelengths. */
static double fr_delta(const polvis_layout *lay, uint32_t i)
{
    const uint32_t n = polvis_layout_channel_count(lay);
#define FR_L(j) polvis_layout_channel_wavelength(lay, (j))
    if (n == 1)
        return 1.0;
    if (i == 0)
        return FR_L(1) - FR_L(0);
    if (i == n - 1)
        return FR_L(n - 1) - FR_L(n - 2);
    return (FR_L(i + 1) - FR_L(i - 1)) / 2.0;
#undef FR_L
}

/* (16.5): v = M (a, b, c), each row left to right. */
static void fr_matrix(const double in[3], double v[3])
{
    static const double m[3][3] = { { 3.2406, -1.5372, -0.4986 }, { -0.9689, 1.8758, 0.0415 },
                                    { 0.0557, -0.2040, 1.0570 } };
    int r;
    for (r = 0; r < 3; r++)
        v[r] = (m[r][0] * in[0] + m[r][1] * in[1]) + m[r][2] * in[2];
}

/* Sum of w_i * I_i over the channels with w_i != 0, left to right, the first term itself; 0 with no
 * term. */
static double fr_sum(const double *w, const double *in, uint32_t n)
{
    double s = 0.0;
    int first = 1;
    uint32_t i;
    for (i = 0; i < n; i++)
        if (w[i] != 0.0) {
            s = first ? w[i] * in[i] : s + w[i] * in[i];
            first = 0;
        }
    return s;
}

/* The display values v of (16.4) at (x, y). */
static void fr_display(const polvis_layout *lay, const fr_img *img, const polvis_filter_params *fp,
                       uint32_t x, uint32_t y, double v[3])
{
    const uint32_t n = polvis_layout_channel_count(lay);
    const polvis_kind kind = polvis_layout_kind(lay);
    double in[FR_MAXP], c[FR_MAXP], a[3][FR_MAXP], xyz[3], ysum = 0.0, csum = 0.0;
    uint32_t i;
    int m;
    assert_true(n <= FR_MAXP);
    for (i = 0; i < n; i++)
        in[i] = fr_intensity(lay, img, fp, i, x, y);
    if (kind == POLVIS_LAYOUT_RGB) {
        for (m = 0; m < 3; m++)
            v[m] = in[m];
        return;
    }
    if (kind == POLVIS_LAYOUT_XYZ) {
        fr_matrix(in, v);
        return;
    }
    for (i = 0; i < n; i++) { /* grey weights of 9.1: 1 (mono, generic), Delta_i (spectral, no ybar) */
        c[i] = kind == POLVIS_LAYOUT_SPECTRAL ? fr_delta(lay, i) : 1.0;
        csum += c[i];
    }
    if (kind == POLVIS_LAYOUT_SPECTRAL) {
        for (i = 0; i < n; i++) {
            const double l = polvis_layout_channel_wavelength(lay, i);
            a[0][i] = polvis__cie_xbar(l) * fr_delta(lay, i);
            a[1][i] = polvis_cie_ybar(l) * fr_delta(lay, i);
            a[2][i] = polvis__cie_zbar(l) * fr_delta(lay, i);
            ysum += a[1][i];
        }
        if (ysum != 0.0) { /* (16.6) */
            for (m = 0; m < 3; m++)
                xyz[m] = fr_sum(a[m], in, n) / ysum;
            fr_matrix(xyz, v);
            return;
        }
    }
    v[0] = v[1] = v[2] = fr_sum(c, in, n) / csum;
}

/* The case's RGB8 image by the rule into want (3 * w * FR_H bytes). */
static void fr_rule(const polvis_layout *lay, const fr_img *img, const polvis_filter_params *fp, uint32_t w,
                    uint8_t *want)
{
    uint32_t x, y;
    int m;
    for (y = 0; y < FR_H; y++)
        for (x = 0; x < w; x++) {
            double v[3];
            fr_display(lay, img, fp, x, y, v);
            for (m = 0; m < 3; m++)
                want[3 * ((size_t)y * w + x) + (size_t)m] = polvis_encode_srgb8(fp->exposure * v[m]);
        }
}

/* The filters: every formula, linear at multiples of 45 degrees, between them and outside [0, 180). */
static const struct {
    uint32_t filter;
    double angle, k;
} fr_filters[] = {
    { POLVIS_FILTER_NONE, 0.0, 1.0 },        { POLVIS_FILTER_LINEAR, 0.0, 1.0 },
    { POLVIS_FILTER_LINEAR, 30.0, 0.3 },     { POLVIS_FILTER_LINEAR, 45.0, 1.0 },
    { POLVIS_FILTER_LINEAR, 90.0, 1.0 },     { POLVIS_FILTER_LINEAR, 135.0, 1.7 },
    { POLVIS_FILTER_LINEAR, 200.5, 1.0 },    { POLVIS_FILTER_LINEAR, -17.25, 0.8 },
    { POLVIS_FILTER_CIRCULAR_RIGHT, 0.0, 1.0 }, { POLVIS_FILTER_CIRCULAR_LEFT, 0.0, 2.0 },
    { POLVIS_FILTER_IMAX, 0.0, 1.0 },        { POLVIS_FILTER_IMIN, 0.0, 1.0 },
    { POLVIS_FILTER_DIFFUSE, 0.0, 0.5 },     { POLVIS_FILTER_SPECULAR, 0.0, 1.0 },
};

/* Every filter, width and kernel form on the layout of names (right- and left-handed). */
static void fr_layout_case(const char *const *names, size_t count, polvis_kind kind)
{
    static const uint32_t widths[] = { FR_MAXW, 131, 64, 67, 6, 1 };
    static uint8_t want[3 * FR_MAXW * FR_H], got[3 * FR_MAXW * FR_H + 16];
    size_t wi, ci, b;
    int hand, isa;
    assert_true(count <= FR_MAXP);
    for (hand = 0; hand < 2; hand++) {
        polvis_layout_params lp;
        polvis_layout *lay = NULL;
        char detail[256] = "";
        polvis_layout_params_init(&lp);
        lp.handedness = hand ? "left" : "right";
        if (polvis_layout_create(&lp, names, count, &lay, detail, sizeof detail) != POLVIS_OK)
            fail_msg("layout of %s: %s", names[0], detail);
        assert_int_equal(polvis_layout_kind(lay), kind);
        for (wi = 0; wi < sizeof widths / sizeof widths[0]; wi++) {
            const uint32_t w = widths[wi];
            fr_img img;
            fr_make(&img, count, w);
            for (ci = 0; ci < sizeof fr_filters / sizeof fr_filters[0]; ci++) {
                polvis_filter_params fp;
                polvis_filter_params_init(&fp);
                fp.filter = fr_filters[ci].filter;
                fp.angle_deg = fr_filters[ci].angle;
                fp.exposure = fr_filters[ci].k;
                fr_rule(lay, &img, &fp, w, want);
                for (isa = 0; isa < POLVIS__ISA_COUNT; isa++) {
                    if (!polvis__isa_available(isa))
                        continue;
                    assert_int_equal(polvis__isa_force(isa), 0);
                    memset(got, 0xa5, sizeof got);
                    assert_result(polvis_filter_render(lay, &fp, img.planes, img.count, w, FR_H, got,
                                                       (ptrdiff_t)w * 3), POLVIS_OK);
                    for (b = 0; b < (size_t)3 * w * FR_H; b++)
                        if (got[b] != want[b])
                            fail_msg("%s: %s layout %s (%s-handed), filter %u at %g, width %u: pixel %zu "
                                     "channel %zu is %u, rule %u", polvis__isa_name(isa),
                                     polvis_layout_kind_name(kind), names[0], hand ? "left" : "right",
                                     fp.filter, fp.angle_deg, w, b / 3, b % 3, got[b], want[b]);
                    for (; b < sizeof got; b++) /* nothing written after the image */
                        assert_int_equal(got[b], 0xa5);
                }
            }
            fr_free(&img);
        }
        polvis_layout_destroy(lay);
    }
    assert_int_equal(polvis__isa_force(-1), 0);
}

#define FR_CASE(names, kind) fr_layout_case((names), sizeof(names) / sizeof((names)[0]), (kind))

static void rgb_layouts_equal_the_rule(void **state_)
{
    static const char *const mitsuba[] = UNIT_MITSUBA_NAMES;
    static const char *const no_s3[] = { "S0.R", "S0.G", "S0.B", "S1.R", "S1.G", "S1.B",
                                         "S2.R", "S2.G", "S2.B" };
    static const char *const s0_only[] = { "S0.B", "S0.G", "S0.R" };
    (void)state_;
    FR_CASE(mitsuba, POLVIS_LAYOUT_RGB);
    FR_CASE(no_s3, POLVIS_LAYOUT_RGB);
    FR_CASE(s0_only, POLVIS_LAYOUT_RGB);
}

static void xyz_layouts_equal_the_rule(void **state_)
{
    static const char *const full[] = { "S0.X", "S0.Y", "S0.Z", "S1.X", "S1.Y", "S1.Z",
                                        "S2.X", "S2.Y", "S2.Z", "S3.X", "S3.Y", "S3.Z" };
    static const char *const circ[] = { "S0.X", "S0.Y", "S0.Z", "S3.X", "S3.Y", "S3.Z" };
    (void)state_;
    FR_CASE(full, POLVIS_LAYOUT_XYZ);
    FR_CASE(circ, POLVIS_LAYOUT_XYZ);
}

static void mono_and_generic_grey_layouts_equal_the_rule(void **state_)
{
    static const char *const mono[] = UNIT_MONO_NAMES;
    static const char *const mono_lin[] = { "S0", "S1", "S2" };
    static const char *const mono_s0[] = { "S0" };
    static const char *const generic[] = { "S0.foo", "S0.B", "S0.IR", "S0.R", "S1.foo", "S1.B",
                                           "S1.IR", "S1.R", "S2.foo", "S2.B", "S2.IR", "S2.R" };
    static const char *const generic_s3[] = { "S0.IR", "S0.UV", "S3.IR", "S3.UV" };
    (void)state_;
    FR_CASE(mono, POLVIS_LAYOUT_MONO);
    FR_CASE(mono_lin, POLVIS_LAYOUT_MONO);
    FR_CASE(mono_s0, POLVIS_LAYOUT_MONO);
    FR_CASE(generic, POLVIS_LAYOUT_GENERIC);
    FR_CASE(generic_s3, POLVIS_LAYOUT_GENERIC);
}

/* 300 and 900 nm have x, y and z weights 0 (omitted), 700 nm a z weight 0; the second layout has no
 * channel in 360..830 nm: the grey of Delta weights. */
static void spectral_layouts_equal_the_rule(void **state_)
{
    static const char *const five[] = {
        "S0.300nm", "S0.450nm", "S0.550nm", "S0.700nm", "S0.900nm", "S1.300nm", "S1.450nm",
        "S1.550nm", "S1.700nm", "S1.900nm", "S2.300nm", "S2.450nm", "S2.550nm", "S2.700nm",
        "S2.900nm", "S3.300nm", "S3.450nm", "S3.550nm", "S3.700nm", "S3.900nm" };
    static const char *const outside[] = { "S0.200nm", "S0.250nm", "S0.330nm", "S1.200nm", "S1.250nm",
                                           "S1.330nm", "S2.200nm", "S2.250nm", "S2.330nm" };
    static const char *const one[] = { "S0.550nm", "S3.550nm" };
    (void)state_;
    assert_dbl_eq(polvis__cie_zbar(700.0), 0.0); /* the case the comment above names */
    FR_CASE(five, POLVIS_LAYOUT_SPECTRAL);
    FR_CASE(outside, POLVIS_LAYOUT_SPECTRAL);
    FR_CASE(one, POLVIS_LAYOUT_SPECTRAL);
}

/* ---- The vector kernels' intensities, bit for bit --------------------------------------------------- */

#if POLVIS__HAVE_X86
/* The filter as the kernels take it, from the public call alone: c2 = 2 I(0, 1, 0, 0) and
 * s2 = 2 I(0, 0, 1, 0) are exact ((0 + c2 + 0) * 0.5 has no rounding). */
static polvis__filt fr_filt(const polvis_filter_params *fp)
{
    static const double e1[4] = { 0.0, 1.0, 0.0, 0.0 }, e2[4] = { 0.0, 0.0, 1.0, 0.0 };
    polvis__filt f;
    double a = 0.0, b = 0.0;
    assert_result(polvis_filter_intensity(fp, e1, &a), POLVIS_OK);
    assert_result(polvis_filter_intensity(fp, e2, &b), POLVIS_OK);
    f.filter = fp->filter;
    f.c2 = fp->filter == POLVIS_FILTER_LINEAR ? 2.0 * a : 0.0;
    f.s2 = fp->filter == POLVIS_FILTER_LINEAR ? 2.0 * b : 0.0;
    f.k = fp->exposure;
    return f;
}

/* The blocks of one row that the kernels see (x0, n): whole, partial, and odd offsets and lengths. */
static const uint32_t fr_spans[][2] = { { 0, 64 }, { 64, 64 }, { 128, 22 }, { 3, 61 }, { 77, 1 }, { 90, 7 } };

/* Each form's intensity of every channel, span and row of the planes of names against the rule
 * (fr_intensity): the same binary64 value, or NaN for NaN. */
static void fr_kernel_case(const char *const *names, size_t count, int isa)
{
    double t[POLVIS__BLOCK];
    size_t ci, si;
    uint32_t i, y, p;
    int hand;
    for (hand = 0; hand < 2; hand++) {
        polvis_layout_params lp;
        polvis_layout *lay = NULL;
        fr_img img;
        polvis_layout_params_init(&lp);
        lp.handedness = hand ? "left" : "right";
        assert_result(polvis_layout_create(&lp, names, count, &lay, NULL, 0), POLVIS_OK);
        fr_make(&img, count, FR_MAXW);
        for (ci = 0; ci < sizeof fr_filters / sizeof fr_filters[0]; ci++) {
            polvis_filter_params fp;
            polvis__filt f;
            polvis_filter_params_init(&fp);
            fp.filter = fr_filters[ci].filter;
            fp.angle_deg = fr_filters[ci].angle;
            f = fr_filt(&fp);
            for (y = 0; y < FR_H; y++)
                for (si = 0; si < sizeof fr_spans / sizeof fr_spans[0]; si++)
                    for (i = 0; i < polvis_layout_channel_count(lay); i++) {
                        const uint32_t x0 = fr_spans[si][0], n = fr_spans[si][1];
                        if (isa == POLVIS__ISA_AVX2)
                            polvis__filter_channel_avx2(lay, &f, img.planes, i, x0, y, n, t);
                        else
                            polvis__filter_channel_sse2(lay, &f, img.planes, i, x0, y, n, t);
                        for (p = 0; p < n; p++) {
                            const double want = fr_intensity(lay, &img, &fp, i, x0 + p, y);
                            if (!(isnan(want) && isnan(t[p])) && memcmp(&want, &t[p], sizeof want) != 0)
                                fail_msg("%s: %s (%s-handed) filter %u at %g, channel %u, pixel %u of row "
                                         "%u: %a, rule %a", polvis__isa_name(isa), names[0],
                                         hand ? "left" : "right", fp.filter, fp.angle_deg, i, x0 + p, y,
                                         t[p], want);
                        }
                    }
        }
        fr_free(&img);
        polvis_layout_destroy(lay);
    }
}
#endif

static void vector_kernels_give_the_rule_bit_for_bit(void **state_)
{
#if POLVIS__HAVE_X86
    static const char *const mitsuba[] = UNIT_MITSUBA_NAMES;
    static const char *const mono[] = UNIT_MONO_NAMES;
    static const char *const no_s3[] = { "S0.X", "S0.Y", "S0.Z", "S1.X", "S1.Y", "S1.Z",
                                         "S2.X", "S2.Y", "S2.Z" };
    static const char *const circ[] = { "S0.IR", "S0.UV", "S3.IR", "S3.UV" };
    int isa;
    (void)state_;
    for (isa = POLVIS__ISA_SSE2; isa <= POLVIS__ISA_AVX2; isa++) {
        if (!unit_form_available(isa))
            continue;
        fr_kernel_case(mitsuba, sizeof mitsuba / sizeof mitsuba[0], isa);
        fr_kernel_case(mono, sizeof mono / sizeof mono[0], isa);
        fr_kernel_case(no_s3, sizeof no_s3 / sizeof no_s3[0], isa);
        fr_kernel_case(circ, sizeof circ / sizeof circ[0], isa);
    }
#else
    (void)state_;
    skip();
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rgb_layouts_equal_the_rule),
        cmocka_unit_test(xyz_layouts_equal_the_rule),
        cmocka_unit_test(mono_and_generic_grey_layouts_equal_the_rule),
        cmocka_unit_test(spectral_layouts_equal_the_rule),
        cmocka_unit_test(vector_kernels_give_the_rule_bit_for_bit),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("filter_render", tests, NULL, NULL);
}
