/* polvis_bench.c - throughput of the libpolvis kernels against memcpy (`make bench-lib`). Not a test:
 * it prints timings only. Synthetic RGB float image (12 planes interleaved, 48 bytes a pixel, the
 * layout of a Mitsuba RGB Stokes render), 1024 x 1024 pixels by default, on one core.
 *
 * Every figure is the least process CPU time of `reps` runs (so other load on the machine matters
 * less), as ns/pixel, next to memcpy of the bytes the kernel reads (reduce: the 48 input bytes of a
 * pixel; shade: its 40-byte reduced record and its cause byte) copied into another buffer: "x memcpy"
 * is kernel time / memcpy time. Each kernel form the CPU runs (scalar reference, SSE2, AVX2;
 * libpolvis/polvis_simd.h) is timed, and its output compared with the scalar form's byte for byte.
 * Every buffer is written once before timing, so no page fault is timed.
 *
 * Usage: polvis_bench [width [height [reps]]]
 *
 * SPDX-License-Identifier: MIT
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "polvis.h"
#include "polvis_simd.h" /* the internal hook polvis__isa_force (static library) */

#define NSHADE 30 /* every mode (10) x overlay (3) */
#define KK_MANY (NSHADE + 1)   /* kernel index of polvis_shade_many */
#define KK_RENDER (NSHADE + 2) /* of polvis_render */
#define NKERNEL (NSHADE + 3)

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + (double)t.tv_nsec * 1e-9;
}

static double best_memcpy(void *dst, const void *src, size_t bytes, int reps)
{
    double best = 1e30;
    int r;
    for (r = 0; r < reps; r++) {
        const double t0 = now();
        memcpy(dst, src, bytes);
        {
            const double t = now() - t0;
            best = t < best ? t : best;
        }
        ((volatile unsigned char *)dst)[bytes / 2] ^= 0; /* keep the copy */
    }
    return best;
}

/* Everything one run measures: the image, the reduced buffers, the NSHADE outputs, the timings. */
typedef struct bench {
    uint32_t w, h;
    int reps;
    size_t px, in_bytes, red_bytes, scratch_bytes;
    float *img;
    unsigned char *scratch;
    double *red, *red0;
    uint8_t *causes, *causes0, *rgb, *rgb0;
    polvis_plane planes[12];
    polvis_layout *layout;
    polvis_render_params p[NSHADE];
    polvis_shade_output out[NSHADE];
    const polvis_shade_output *outp[NSHADE];
    /* [kernel][isa]: 0 reduce, 1..NSHADE shades, KK_MANY shade_many (all of them), KK_RENDER render top/direct */
    double t[NKERNEL][POLVIS__ISA_COUNT];
    int same[NKERNEL][POLVIS__ISA_COUNT];
    double mc_reduce, mc_shade;
} bench;

static void bench_free(bench *b)
{
    polvis_layout_destroy(b->layout);
    free(b->img);
    free(b->scratch);
    free(b->red);
    free(b->red0);
    free(b->causes);
    free(b->causes0);
    free(b->rgb);
    free(b->rgb0);
}

/* The buffers, every one written once (no page fault is timed). 0, or 1 (bad size, out of memory). */
static int bench_alloc(bench *b, int argc, char **argv)
{
    memset(b, 0, sizeof *b);
    b->w = argc > 1 ? (uint32_t)atoi(argv[1]) : 1024u;
    b->h = argc > 2 ? (uint32_t)atoi(argv[2]) : 1024u;
    b->reps = argc > 3 ? atoi(argv[3]) : 3;
    b->px = (size_t)b->w * b->h;
    b->in_bytes = b->px * 12 * sizeof(float);
    b->red_bytes = b->px * POLVIS_REDUCED_STRIDE * sizeof(double);
    b->scratch_bytes = b->in_bytes > b->red_bytes + b->px ? b->in_bytes : b->red_bytes + b->px;
    b->img = malloc(b->in_bytes);
    b->scratch = malloc(b->scratch_bytes);
    b->red = malloc(b->red_bytes);
    b->red0 = malloc(b->red_bytes);
    b->causes = malloc(b->px);
    b->causes0 = malloc(b->px);
    b->rgb = malloc(b->px * 3 * NSHADE);
    b->rgb0 = malloc(b->px * 3 * NSHADE);
    if (b->w == 0 || b->h == 0 || b->reps < 1 || b->img == NULL || b->scratch == NULL || b->red == NULL
        || b->red0 == NULL || b->causes == NULL || b->causes0 == NULL || b->rgb == NULL || b->rgb0 == NULL) {
        fprintf(stderr, "polvis_bench: bad size or out of memory\n");
        return 1;
    }
    memset(b->scratch, 1, b->scratch_bytes);
    memset(b->red, 0, b->red_bytes);
    memset(b->red0, 0, b->red_bytes);
    memset(b->causes, 0, b->px);
    memset(b->causes0, 0, b->px);
    memset(b->rgb, 0, b->px * 3 * NSHADE);
    memset(b->rgb0, 0, b->px * 3 * NSHADE);
    return 0;
}

/* The synthetic image (S0 in [0, 1), |S1..S3| < S0 / 2), its 12 planes and the layout. 0 or 1. */
static int bench_image(bench *b)
{
    static const char *const names[] = { "S0.R", "S0.G", "S0.B", "S1.R", "S1.G", "S1.B",
                                         "S2.R", "S2.G", "S2.B", "S3.R", "S3.G", "S3.B" };
    unsigned long long seed = 88172645463325252ull;
    float *img = b->img;
    size_t i;
    uint32_t c;
    for (i = 0; i < b->px; i++) {
        for (c = 0; c < 12; c++) {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            img[i * 12 + c] = (float)((double)(seed >> 11) * 0x1p-53);
        }
        for (c = 3; c < 12; c++)
            img[i * 12 + c] = (img[i * 12 + c] - 0.5f) * img[i * 12 + c % 3] * 0.6f;
    }
    for (c = 0; c < 12; c++) {
        b->planes[c].data = img + c;
        b->planes[c].x_stride = (ptrdiff_t)(12 * sizeof *img);
        b->planes[c].y_stride = (ptrdiff_t)(12 * sizeof *img) * (ptrdiff_t)b->w;
        b->planes[c].type = POLVIS_SAMPLE_FLOAT;
        b->planes[c].reserved = 0;
    }
    return polvis_layout_create(NULL, names, 12, &b->layout, NULL, 0) != POLVIS_OK;
}

/* The 30 shades (10 modes x 3 overlays, spec 1.2 defaults), each into its own part of rgb. */
static void bench_outputs(bench *b)
{
    uint32_t mode, overlay;
    int j;
    for (j = 0, mode = POLVIS_MODE_DOP; mode <= POLVIS_MODE_AOLP_DOLP; mode++)
        for (overlay = POLVIS_OVERLAY_NONE; overlay <= POLVIS_OVERLAY_LUMINANCE; overlay++, j++) {
            polvis_render_params_init(&b->p[j]);
            b->p[j].mode = mode;
            b->p[j].overlay = overlay;
            polvis_shade_output_init(&b->out[j]);
            b->out[j].params = &b->p[j];
            b->out[j].rgb8 = b->rgb + (size_t)j * b->px * 3;
            b->out[j].rgb_stride = (ptrdiff_t)b->w * 3;
            b->outp[j] = &b->out[j];
        }
}

/* Kernel kk once. */
static polvis_result bench_kernel(bench *b, int kk)
{
    if (kk == 0)
        return polvis_reduce(b->layout, b->planes, 12, b->w, b->h, b->red, b->causes);
    if (kk <= NSHADE)
        return polvis_shade(&b->p[kk - 1], b->red, b->causes, b->w, b->h, b->out[kk - 1].rgb8,
                            b->out[kk - 1].rgb_stride, NULL);
    if (kk == KK_MANY)
        return polvis_shade_many(b->outp, NSHADE, b->red, b->causes, b->w, b->h, NULL);
    return polvis_render(b->layout, &b->p[4], b->planes, 12, b->w, b->h, b->rgb, (ptrdiff_t)b->w * 3, NULL);
}

/* Compares kernel kk's output under isa with the scalar form's (which it keeps as the reference). */
static void bench_compare(bench *b, int kk, int isa)
{
    const size_t px = b->px;
    if (kk == 0) {
        if (isa == POLVIS__ISA_SCALAR) {
            memcpy(b->red0, b->red, b->red_bytes);
            memcpy(b->causes0, b->causes, px);
        } else {
            b->same[kk][isa] = memcmp(b->red0, b->red, b->red_bytes) == 0 && memcmp(b->causes0, b->causes, px) == 0;
        }
    } else if (kk <= NSHADE) {
        uint8_t *o = b->out[kk - 1].rgb8, *o0 = b->rgb0 + (size_t)(kk - 1) * px * 3;
        if (isa == POLVIS__ISA_SCALAR)
            memcpy(o0, o, px * 3);
        else
            b->same[kk][isa] = memcmp(o0, o, px * 3) == 0;
    } else if (kk == KK_MANY) {
        b->same[kk][isa] = memcmp(b->rgb0, b->rgb, px * 3 * NSHADE) == 0;
    } else {
        b->same[kk][isa] = memcmp(b->rgb0 + 4 * px * 3, b->rgb, px * 3) == 0;
    }
}

/* Times every kernel under every form the CPU runs (least of reps) and compares the outputs. 0 or 1. */
static int bench_time(bench *b)
{
    int isa, kk, r;
    /* one untimed run, so that the first timed kernel does not pay for cold caches and TLBs */
    if (polvis_reduce(b->layout, b->planes, 12, b->w, b->h, b->red, b->causes) != POLVIS_OK)
        return 1;
    for (isa = 0; isa < POLVIS__ISA_COUNT; isa++) {
        for (kk = 0; kk < NKERNEL; kk++) {
            b->t[kk][isa] = -1.0;
            b->same[kk][isa] = 1;
        }
        if (polvis__isa_force(isa) != 0)
            continue;
        for (kk = 0; kk < NKERNEL; kk++) {
            double best = 1e30;
            for (r = 0; r < b->reps; r++) {
                double t0 = now(), dt;
                polvis_result rc = bench_kernel(b, kk);
                dt = now() - t0;
                if (rc != POLVIS_OK) {
                    fprintf(stderr, "polvis_bench: kernel %d failed: %s\n", kk, polvis_result_message(rc));
                    return 1;
                }
                best = dt < best ? dt : best;
            }
            b->t[kk][isa] = best * 1e9 / (double)b->px;
            bench_compare(b, kk, isa);
        }
    }
    (void)polvis__isa_force(-1);
    return 0;
}

static void print_header(const bench *b)
{
    char line[256];
    FILE *f;
    int isa;
    printf("libpolvis %s kernels: %u x %u RGB float pixels (12 planes, 48 B/pixel), one core, "
           "least CPU time of %d runs\n", polvis_version_string(), b->w, b->h, b->reps);
    printf("memcpy of the bytes read: reduce %.2f ns/pixel (48 B), shade %.2f ns/pixel (41 B)\n",
           b->mc_reduce, b->mc_shade);
    f = fopen("/proc/cpuinfo", "r");
    while (f != NULL && fgets(line, sizeof line, f) != NULL)
        if (strncmp(line, "model name", 10) == 0) {
            printf("CPU: %s", strchr(line, ':') != NULL ? strchr(line, ':') + 2 : line);
            break;
        }
    if (f != NULL)
        fclose(f);
    printf("automatic choice on this CPU: %s\n\n", polvis__isa_name(polvis__isa()));
    printf("| %-34s |", "kernel (ns/pixel)");
    for (isa = 0; isa < POLVIS__ISA_COUNT; isa++)
        printf(" %8s |", polvis__isa_name(isa));
    printf(" best Mpixel/s | best x memcpy | target |\n|%s|", "------------------------------------");
    for (isa = 0; isa < POLVIS__ISA_COUNT; isa++)
        printf("----------|");
    printf("---------------|---------------|--------|\n");
}

/* Kernel kk's row of the table. */
static void print_row(const bench *b, int kk)
{
    char label[64];
    double best = 1e30, target, mc;
    int isa;
    if (kk == 0) {
        snprintf(label, sizeof label, "polvis_reduce (+causes)");
        target = 20.0;
        mc = b->mc_reduce;
    } else if (kk <= NSHADE) {
        snprintf(label, sizeof label, "polvis_shade %s/%s", polvis_mode_name(b->p[kk - 1].mode),
                 polvis_overlay_name(b->p[kk - 1].overlay));
        target = 10.0;
        mc = b->mc_shade;
    } else if (kk == KK_MANY) {
        snprintf(label, sizeof label, "polvis_shade_many (%d outputs)", NSHADE);
        target = 10.0 * NSHADE;
        mc = b->mc_shade;
    } else {
        snprintf(label, sizeof label, "polvis_render top/direct");
        target = 30.0;
        mc = b->mc_reduce;
    }
    printf("| %-34s |", label);
    for (isa = 0; isa < POLVIS__ISA_COUNT; isa++) {
        if (b->t[kk][isa] < 0.0) {
            printf(" %8s |", "-");
            continue;
        }
        printf(" %7.1f%s |", b->t[kk][isa], b->same[kk][isa] ? " " : "!");
        best = b->t[kk][isa] < best ? b->t[kk][isa] : best;
    }
    printf(" %13.1f | %13.1f | %s %4.0f |\n", 1e3 / best, best / mc, best <= target ? "<=" : "> ", target);
}

/* The table and the verdict of the byte-for-byte comparison: 0, or 1 when a vector form differs. */
static int print_table(const bench *b)
{
    int kk, isa;
    print_header(b);
    for (kk = 0; kk < NKERNEL; kk++)
        print_row(b, kk);
    for (kk = 0; kk < NKERNEL; kk++)
        for (isa = 0; isa < POLVIS__ISA_COUNT; isa++)
            if (!b->same[kk][isa]) {
                printf("\nFAILED: a vector form's output differs from the scalar form's (marked !)\n");
                return 1;
            }
    printf("\nEvery vector form's output is the scalar form's, byte for byte. Targets (issue 11): reduce"
           " <= 20, each shade <= 10 ns/pixel; polvis_render = reduce + one shade; shade_many = 30"
           " shades.\nThe SSE2 reduction and the SSE2 sanity shades run the scalar code (see"
           " libpolvis/polvis_simd.h): their columns differ by measurement noise only.\n");
    return 0;
}

int main(int argc, char **argv)
{
    static bench b; /* about 4 KiB of tables: not on the stack */
    if (bench_alloc(&b, argc, argv) != 0 || bench_image(&b) != 0)
        return 1;
    bench_outputs(&b);
    b.mc_reduce = best_memcpy(b.scratch, b.img, b.in_bytes, b.reps) * 1e9 / (double)b.px;
    b.mc_shade = best_memcpy(b.scratch, b.red, b.red_bytes, b.reps) * 1e9 / (double)b.px;
    b.mc_shade += best_memcpy(b.scratch + b.red_bytes, b.causes, b.px, b.reps) * 1e9 / (double)b.px;
    if (bench_time(&b) != 0 || print_table(&b) != 0)
        return 1;
    bench_free(&b);
    return 0;
}
