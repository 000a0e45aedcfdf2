/* test_wheel.c - polvis_wheel.c and the intensity maps (spec 1.2, 21 and 23) against the frozen output of
 * polanalyser 3.0.0 (tests/data/polanalyser-ref/polanalyser-3.0.0-colour.tsv, written by
 * tests/cli/polanalyser_ref.py under `make polanalyser-ref`; no polanalyser is needed here):
 *   - the `hsv` wheel within 1 code of applyColorToAoLP(cvtStokesToAoLP(S)) on every pixel (21.7), through
 *     polvis_wheel_code and through the stand-alone `aolp` plot;
 *   - Imax, Imin, Diffuse and Specular of (23.1) bit for bit equal to cvtStokesToImax/Imin/Diffuse/Specular
 *     (the same operations in the same order);
 *   - and, as a measurement printed but not asserted, how far `aolp-dolp` (linear light) is from
 *     polanalyser's value = DoLP (sRGB codes), Clarification 33.
 * Also the wheel API's arguments and the round trip of 21.4 for every code, and the tables of
 * polvis_wheel_table.c: each linear value bit for bit against (21.4) of spec/wheel-cet-cbc1.csv's entry
 * (or of code / 255), evaluated here with the C library's pow. */
#include "unit_helpers.h"
#include "polvis_internal.h"

#define CBC1_CSV POLVIS_SPEC_DIR "/wheel-cet-cbc1.csv"
#define PA_TSV POLVIS_SPEC_DIR "/../tests/data/polanalyser-ref/polanalyser-3.0.0-colour.tsv"

static void hsv_wheel_and_intensity_maps_match_polanalyser(void **state)
{
    FILE *fp = fopen(PA_TSV, "r");
    static char line[1024];
    char *f[16];
    int rows = 0, bad = 0, exact = 0, far_v = 0;
    (void)state;
    assert_non_null(fp);
    while (fgets(line, sizeof line, fp)) {
        polvis_render_params rp;
        polvis_filter_params fpar;
        double s[4] = { 0.0, 0.0, 0.0, 0.0 }, lin[3], want[4];
        uint8_t code[3];
        int k, m;
        if (line[0] == '#')
            continue;
        if (unit_split_tabs(line, f, 16) != 13 || unit_read_double(f[0], &s[0]) || unit_read_double(f[1], &s[1])
            || unit_read_double(f[2], &s[2])) {
            bad++;
            continue;
        }
        rows++;
        assert_result(polvis_wheel_code(POLVIS_WHEEL_HSV, s[1], s[2], code), POLVIS_OK);
        polvis_render_params_init(&rp);
        rp.mode = POLVIS_MODE_AOLP;
        rp.wheel = POLVIS_WHEEL_HSV;
        assert_result(polvis_shade_linear(&rp, s, 0.5, 0, lin), POLVIS_OK);
        for (k = 0; k < 3; k++) {
            const int pa = atoi(f[5 - k]); /* polanalyser writes B, G, R */
            if (abs((int)code[k] - pa) > 1 || abs((int)polvis_encode_srgb8(lin[k]) - pa) > 1) {
                print_error("S = (%s, %s, %s): hsv %u,%u,%u, polanalyser (BGR) %s,%s,%s\n", f[0], f[1], f[2],
                            code[0], code[1], code[2], f[3], f[4], f[5]);
                bad++;
                break;
            }
        }
        exact += code[0] == atoi(f[5]) && code[1] == atoi(f[4]) && code[2] == atoi(f[3]);
        rp.mode = POLVIS_MODE_AOLP_DOLP;
        assert_result(polvis_shade_linear(&rp, s, 0.5, 0, lin), POLVIS_OK);
        for (k = 0; k < 3; k++)
            if (abs((int)polvis_encode_srgb8(lin[k]) - atoi(f[8 - k])) > 1)
                far_v++;
        polvis_filter_params_init(&fpar);
        for (m = 0; m < 4; m++) {
            double i = 0.0;
            fpar.filter = POLVIS_FILTER_IMAX + (uint32_t)m;
            assert_result(polvis_filter_intensity(&fpar, s, &i), POLVIS_OK);
            if (unit_read_double(f[9 + m], &want[m]) != 0 || memcmp(&i, &want[m], sizeof i) != 0) {
                print_error("S = (%s, %s, %s): intensity map %d is %.17g, polanalyser %s\n", f[0], f[1], f[2], m, i,
                            f[9 + m]);
                bad++;
            }
        }
    }
    fclose(fp);
    print_message("polanalyser colour reference: %d pixels, hsv equal on %d, within 1 code on all but %d; "
                  "aolp-dolp vs value=DoLP: %d channels differ by more than 1 (informative)\n",
                  rows, exact, bad, far_v);
    assert_int_equal(rows, 1200);
    assert_int_equal(bad, 0);
}

/* (21.4) as the spec writes it. */
static double rule_lin(double v)
{
    return v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
}

static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static void wheel_tables_are_the_csv_and_rule_21_4(void **state)
{
    FILE *fp = fopen(CBC1_CSV, "r");
    static char line[256];
    int rows = 0, c, k;
    (void)state;
    assert_non_null(fp);
    while (fgets(line, sizeof line, fp)) {
        char *f[8];
        double v[3];
        int i;
        if (line[0] == '#' || line[0] == 'i')
            continue; /* comments and the header "index,R,G,B" */
        for (i = 0; line[i] != '\0'; i++)
            if (line[i] == ',')
                line[i] = '\t';
        assert_int_equal(unit_split_tabs(line, f, 8), 4);
        i = atoi(f[0]);
        assert_int_equal(i, rows);
        for (k = 0; k < 3; k++) {
            assert_int_equal(unit_read_double(f[k + 1], &v[k]), 0);
            assert_true(same_bits(polvis__wheel_cbc1_lin[i][k], rule_lin(v[k])));
        }
        rows++;
    }
    fclose(fp);
    assert_int_equal(rows, 256);
    for (c = 0; c < 256; c++)
        assert_true(same_bits(polvis__wheel_hsv_lin[c], rule_lin(c / 255.0)));
}

static void wheel_round_trip_and_arguments(void **state)
{
    uint8_t code[3] = { 7, 7, 7 };
    int c;
    (void)state;
    assert_result(polvis_wheel_code(POLVIS_WHEEL_HSV, 1.0, 0.0, NULL), POLVIS_ERR_INVALID_ARGUMENT);
    assert_result(polvis_wheel_code(2, 1.0, 0.0, code), POLVIS_ERR_BAD_PARAM);
    assert_int_equal(code[0], 7); /* nothing written on failure */
    assert_result(polvis_wheel_code(POLVIS_WHEEL_HSV, NAN, 0.0, code), POLVIS_OK); /* t = 0: red */
    assert_int_equal(code[0], 255);
    assert_int_equal(code[1], 0);
    /* H is entry 0 of each wheel; the vertical is hue step 89 (t = 0.5) and CET-CBC1 entry 128 */
    assert_result(polvis_wheel_code(POLVIS_WHEEL_CYCLIC, 1.0, 0.0, code), POLVIS_OK);
    assert_true(code[0] == 62 && code[1] == 135 && code[2] == 234); /* (0.24364, 0.52802, 0.91769) x 255 */
    assert_result(polvis_wheel_code(POLVIS_WHEEL_HSV, -1.0, 0.0, code), POLVIS_OK);
    assert_true(code[0] == 0 && code[1] == 255 && code[2] == 247); /* s = 2, m = 29: (0, 255, 247) */
    for (c = 0; c < 256; c++) { /* 21.4: lin(c / 255) encodes back to c */
        const double v = c / 255.0;
        const double l = v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
        assert_int_equal(polvis_encode_srgb8(l), c);
    }
    assert_string_equal(polvis_wheel_name(POLVIS_WHEEL_HSV), "hsv");
    assert_string_equal(polvis_palette_name(POLVIS_PALETTE_CB), "cb");
    assert_null(polvis_wheel_name(2));
    assert_null(polvis_palette_name(2));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hsv_wheel_and_intensity_maps_match_polanalyser),
        cmocka_unit_test(wheel_round_trip_and_arguments),
        cmocka_unit_test(wheel_tables_are_the_csv_and_rule_21_4),
    };
    unit_test_filter();
    return cmocka_run_group_tests_name("wheel", tests, NULL, NULL);
}
