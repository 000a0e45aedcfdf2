/* polvis_render.c - the batch calls over strided planes: polvis_reduce, polvis_shade, polvis_render
 * and the automatic exposure sums.
 *
 * Spec sections: 9.5 (automatic exposure k, R8), 10.2 (per-cause pixel counts, R12; with the noise floor
 * and the cause DARK of spec 1.2, 24.1 and 24.3: polvis_dark_causes) and 2.3 (plane
 * extents and sample types, checked here). The pixels are reduced by polvis_weights.c (4.5, 9.1,
 * with the sanity causes of 10 from polvis_sanity.h) and shaded by polvis_pixel.c (8, 9.4, 10.3,
 * 11.1): this file checks the arguments and walks the image in blocks of POLVIS__BLOCK pixels on
 * the stack; nothing is allocated. polvis_render in a vector form, without counts and outside SANITY,
 * reduces a block straight into the arrays the shading kernels read (no records in between).
 *
 * SPDX-License-Identifier: MIT
 */
#include <float.h>
#include <limits.h>

#include "polvis_internal.h"
#include "polvis_sanity.h"
#include "polvis_simd.h"

/* ---- Argument checks ------------------------------------------------------------------------------- */

static size_t polvis__sample_size(uint32_t type)
{
    switch (type) {
    case POLVIS_SAMPLE_HALF: return 2;
    case POLVIS_SAMPLE_FLOAT: return sizeof(float);
    case POLVIS_SAMPLE_DOUBLE: return sizeof(double);
    case POLVIS_SAMPLE_UINT: return sizeof(uint32_t);
    default: return 0;
    }
}

static uintmax_t polvis__abs_stride(ptrdiff_t s)
{
    return s < 0 ? (uintmax_t)0 - (uintmax_t)s : (uintmax_t)s;
}

/* Planes used by the layout: data, type, reserved, and byte offsets that fit in ptrdiff_t. */
polvis_result polvis__check_planes(const polvis_layout *layout, const polvis_plane *planes,
                                   size_t plane_count, uint32_t width, uint32_t rows)
{
    const uintmax_t lim = (uintmax_t)PTRDIFF_MAX;
    size_t t;
    if (layout == NULL || planes == NULL || plane_count != layout->name_count || width == 0
        || rows == 0)
        return POLVIS_ERR_INVALID_ARGUMENT;
    for (t = 0; t < (size_t)4 * layout->n; t++) {
        const int32_t idx = layout->index[t];
        const polvis_plane *pl;
        uintmax_t ax, ay, size;
        if (idx < 0)
            continue;
        pl = &planes[idx];
        size = polvis__sample_size(pl->type);
        if (pl->data == NULL || size == 0 || pl->reserved != 0)
            return POLVIS_ERR_INVALID_ARGUMENT;
        ax = polvis__abs_stride(pl->x_stride);
        ay = polvis__abs_stride(pl->y_stride);
        /* (width-1)|xs| + (rows-1)|ys| + size must not overflow ptrdiff_t. */
        if (ax != 0 && (uintmax_t)(width - 1u) > lim / ax)
            return POLVIS_ERR_INVALID_ARGUMENT;
        ax *= (uintmax_t)(width - 1u);
        if (ay != 0 && (uintmax_t)(rows - 1u) > lim / ay)
            return POLVIS_ERR_INVALID_ARGUMENT;
        ay *= (uintmax_t)(rows - 1u);
        if (ax > lim - size || ay > lim - size - ax)
            return POLVIS_ERR_INVALID_ARGUMENT;
    }
    return POLVIS_OK;
}

double polvis__sample_at(const polvis_plane *pl, uint32_t x, uint32_t y)
{
    const char *p = (const char *)pl->data + (ptrdiff_t)y * pl->y_stride + (ptrdiff_t)x * pl->x_stride;
    switch (pl->type) {
    case POLVIS_SAMPLE_HALF: {
        uint16_t h;
        memcpy(&h, p, sizeof h);
        return polvis__half_to_double(h);
    }
    case POLVIS_SAMPLE_FLOAT: {
        float v;
        memcpy(&v, p, sizeof v);
        return (double)v;
    }
    case POLVIS_SAMPLE_DOUBLE: {
        double v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    default: {
        uint32_t u;
        memcpy(&u, p, sizeof u);
        return (double)u;
    }
    }
}

/* width * rows * per_pixel elements of elem bytes fit in size_t. */
static int polvis__fits(uint32_t width, uint32_t rows, size_t per_pixel, size_t elem)
{
    const size_t max = (size_t)-1;
    size_t px;
    if (rows != 0 && (size_t)width > max / rows)
        return 0;
    px = (size_t)width * rows;
    if (px != 0 && per_pixel * elem > max / px)
        return 0;
    return 1;
}

/* rgb8 rows of 3 * width bytes at rgb8 + r * rgb_stride must not overlap nor overflow. */
int polvis__rgb_ok(const uint8_t *rgb8, ptrdiff_t rgb_stride, uint32_t width, uint32_t rows)
{
    const uintmax_t row = 3u * (uintmax_t)width, as = polvis__abs_stride(rgb_stride);
    if (rgb8 == NULL || row > (uintmax_t)PTRDIFF_MAX)
        return 0;
    if (rows > 1u) {
        if (as < row || (uintmax_t)(rows - 1u) > (uintmax_t)PTRDIFF_MAX / as)
            return 0;
        if (as * (rows - 1u) > (uintmax_t)PTRDIFF_MAX - row)
            return 0;
    }
    return 1;
}

/* ---- Kernel forms and their dispatch (polvis_simd.h) ------------------------------------------- */

static int polvis__forced = -1;

int polvis__isa_available(int isa)
{
    switch (isa) {
    case POLVIS__ISA_SCALAR:
        return 1;
#if POLVIS__HAVE_X86 && defined(__SSE2__)
    case POLVIS__ISA_SSE2:
        return 1;
#if defined(__GNUC__)
    case POLVIS__ISA_AVX2:
        __builtin_cpu_init(); /* idempotent; checks the OS saves the YMM registers too */
        return __builtin_cpu_supports("avx2") != 0;
#endif
#endif
    default:
        return 0;
    }
}

int polvis__isa(void)
{
    if (polvis__forced >= 0)
        return polvis__forced;
    if (polvis__isa_available(POLVIS__ISA_AVX2))
        return POLVIS__ISA_AVX2;
    if (polvis__isa_available(POLVIS__ISA_SSE2))
        return POLVIS__ISA_SSE2;
    return POLVIS__ISA_SCALAR;
}

int polvis__isa_force(int isa)
{
    if (isa != -1 && !polvis__isa_available(isa))
        return -1;
    polvis__forced = isa;
    return 0;
}

const char *polvis__isa_name(int isa)
{
    static const char *const names[POLVIS__ISA_COUNT] = { "scalar", "sse2", "avx2" };
    return isa >= 0 && isa < POLVIS__ISA_COUNT ? names[isa] : "?";
}

void polvis__reduce_block_isa(int isa, const polvis__red *red, const polvis_plane *planes,
                              uint32_t x0, uint32_t y, size_t n, double *reduced, uint8_t *causes)
{
#if POLVIS__HAVE_X86 && defined(__SSE2__)
    if (isa == POLVIS__ISA_AVX2) {
        polvis__reduce_block_avx2(red, planes, x0, y, n, reduced, causes);
        return;
    }
#endif
    (void)isa;
    polvis__reduce_block(red, planes, x0, y, n, reduced, causes);
}

void polvis__encode_block_isa(int isa, double k, double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb)
{
    size_t p, c;
#if POLVIS__HAVE_X86 && defined(__SSE2__)
    if (isa == POLVIS__ISA_AVX2) {
        polvis__encode_block_avx2(k, v, n, rgb);
        return;
    }
    if (isa == POLVIS__ISA_SSE2) {
        polvis__encode_block_sse2(k, v, n, rgb);
        return;
    }
#endif
    (void)isa;
    for (p = 0; p < n; p++)
        for (c = 0; c < 3; c++)
            rgb[3 * p + c] = polvis_encode_srgb8(k * v[c][p]);
}

/* The same records as polvis__reduce_block_isa, into soa (for the shading kernels of a vector form). */
static void polvis__reduce_soa_isa(int isa, const polvis__red *red, const polvis_plane *planes,
                                   uint32_t x0, uint32_t y, size_t n, polvis__soa *soa)
{
#if POLVIS__HAVE_X86 && defined(__SSE2__)
    if (isa == POLVIS__ISA_AVX2) {
        polvis__reduce_block_soa_avx2(red, planes, x0, y, n, soa);
        return;
    }
#endif
    (void)isa;
    polvis__reduce_block_soa(red, planes, x0, y, n, soa);
}

/* A block of n <= POLVIS__BLOCK records already in soa, with a vector form, into m <= POLVIS__SAME
 * outputs params[j] -> rgb[j] of the same F and C (polvis__same_colour); not for SANITY, which every
 * form shades with the scalar polvis__shade_run (its outputs are flag colours and the grey, mostly 0,
 * which the scalar encoder's shortcuts handle faster than a vector form). An AoLP mode first gets its
 * wheel's colours into soa (once per block and wheel, by the form's polvis__soa_wheel). */
static void polvis__shade_soa(int isa, const polvis_render_params *const *params, size_t m,
                              polvis__soa *soa, size_t n, uint8_t *const *rgb)
{
#if POLVIS__HAVE_X86 && defined(__SSE2__)
    if (isa == POLVIS__ISA_AVX2) {
        if (params[0]->mode >= POLVIS_MODE_AOLP)
            polvis__soa_wheel_avx2(soa, params[0]->wheel, n);
        polvis__shade_block_avx2(params, m, soa, n, rgb);
        return;
    }
    if (params[0]->mode >= POLVIS_MODE_AOLP)
        polvis__soa_wheel_sse2(soa, params[0]->wheel, n);
    polvis__shade_block_sse2(params, m, soa, n, rgb);
#else
    (void)isa, (void)params, (void)m, (void)soa, (void)n, (void)rgb;
#endif
}

/* Whether a and b (checked params of one vector mode) have the same F and C, which polvis__mode_cf
 * computes from the mode, the palette, the noise floor, the wheel and, in the raw component form, the
 * exposure: then they differ at most in the overlay and the exposure of the overlay's grey. */
static int polvis__same_colour(const polvis_render_params *a, const polvis_render_params *b)
{
    const uint32_t raw = a->flags & POLVIS_RENDER_RAW;
    return a->mode == b->mode && a->palette == b->palette && a->min_s0 == b->min_s0 && a->wheel == b->wheel
           && raw == (b->flags & POLVIS_RENDER_RAW) && (raw == 0u || a->exposure == b->exposure);
}

/* Whether the mode has a vector form: every mode (with either palette and any noise floor) but SANITY,
 * which is scalar in every form (see polvis__shade_soa). The AoLP modes of spec 1.2 (21) take the wheel
 * colours from the form's polvis__soa_wheel (polvis_wheelkern.h) and the rest in vectors. */
static int polvis__vector_mode(const polvis_render_params *params)
{
    return params->mode != POLVIS_MODE_SANITY;
}

/* n records (AoS, as polvis_reduce writes them) to n RGB triples with the form isa. */
static void polvis__shade_isa(int isa, const polvis_render_params *params, const double *reduced,
                              const uint8_t *causes, size_t n, uint8_t *rgb)
{
    polvis__soa soa;
    size_t x;
    if (isa == POLVIS__ISA_SCALAR || !polvis__vector_mode(params)) {
        polvis__shade_run(params, reduced, causes, n, rgb);
        return;
    }
    for (x = 0; x < n; x += POLVIS__BLOCK) {
        const size_t m = n - x < POLVIS__BLOCK ? n - x : POLVIS__BLOCK;
        uint8_t *out = rgb + 3 * x;
        polvis__soa_load(reduced + x * POLVIS_REDUCED_STRIDE, m, &soa);
        polvis__shade_soa(isa, &params, 1, &soa, m, &out);
    }
}

/* ---- The block iterator ------------------------------------------------------------------------ */

/* Walks width x rows pixels row-major in blocks of at most POLVIS__BLOCK pixels of one row:
 *   polvis__blocks it; polvis__blocks_init(&it, width, rows);
 *   while (polvis__blocks_next(&it)) { ... it.x, it.y, it.n, it.at ... }
 * The column advances by the block length, so it never wraps even for width near 2^32. */
typedef struct polvis__blocks {
    uint32_t width, rows;
    uint32_t x, y;  /* first pixel of the current block */
    size_t n;       /* its length, 1 .. POLVIS__BLOCK */
    size_t at;      /* its row-major index, y * width + x */
} polvis__blocks;

static void polvis__blocks_init(polvis__blocks *it, uint32_t width, uint32_t rows)
{
    it->width = width;
    it->rows = rows;
    it->x = 0;
    it->y = 0;
    it->n = 0;
    it->at = 0;
}

static int polvis__blocks_next(polvis__blocks *it)
{
    if (it->n != 0) {
        it->x += (uint32_t)it->n;
        if (it->x == it->width) {
            it->x = 0;
            it->y++;
        }
    }
    if (it->y >= it->rows || it->width == 0)
        return 0;
    it->n = it->width - it->x < POLVIS__BLOCK ? it->width - it->x : POLVIS__BLOCK;
    it->at = (size_t)it->y * it->width + it->x;
    return 1;
}

polvis_result polvis_reduce(const polvis_layout *layout, const polvis_plane *planes,
                            size_t plane_count, uint32_t width, uint32_t rows, double *reduced,
                            uint8_t *causes)
{
    polvis__red ctx;
    polvis__blocks it;
    polvis_result rc;
    int isa;
    if (reduced == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__check_planes(layout, planes, plane_count, width, rows);
    if (rc != POLVIS_OK)
        return rc;
    if (!polvis__fits(width, rows, POLVIS_REDUCED_STRIDE, sizeof(double)))
        return POLVIS_ERR_INVALID_ARGUMENT;
    polvis__red_init(&ctx, layout);
    polvis__blocks_init(&it, width, rows);
    isa = polvis__isa();
    while (polvis__blocks_next(&it))
        polvis__reduce_block_isa(isa, &ctx, planes, it.x, it.y, it.n,
                             reduced + it.at * POLVIS_REDUCED_STRIDE,
                             causes != NULL ? causes + it.at : NULL);
    return POLVIS_OK;
}

/* ---- Shading (spec R11-R13; counts: spec 10.2) ------------------------------------------------- */

/* Adds the causes of n reduced records, with the noise floor t of spec 24.1 (DARK into counts->dark,
 * which polvis__counts_ok has checked is inside the caller's struct when t > 0). */
static void polvis__count(polvis_sanity_counts *counts, const uint8_t *causes, const double *reduced,
                          size_t n, double t)
{
    size_t p;
    for (p = 0; p < n; p++) {
        const uint32_t c = polvis__dark(causes[p], reduced[p * POLVIS_REDUCED_STRIDE], t);
        if (c == POLVIS_SANITY_DARK)
            counts->dark++;
        else
            counts->count[c]++;
    }
}

polvis_result polvis_dark_causes(double min_s0, const double *reduced, size_t pixels, uint8_t *causes)
{
    size_t p;
    if (reduced == NULL || causes == NULL || pixels == 0
        || pixels > (size_t)-1 / (POLVIS_REDUCED_STRIDE * sizeof(double)))
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (!isfinite(min_s0) || !(min_s0 >= 0.0))
        return POLVIS_ERR_BAD_PARAM;
    for (p = 0; p < pixels; p++)
        causes[p] = (uint8_t)polvis__dark(causes[p], reduced[p * POLVIS_REDUCED_STRIDE], min_s0);
    return POLVIS_OK;
}

/* counts, if given, carries a valid size tag, and holds `dark` when a noise floor t > 0 is given. */
static int polvis__counts_ok(const polvis_sanity_counts *counts, double t)
{
    return counts == NULL
        || (polvis__size_ok(counts->size, POLVIS_SANITY_COUNTS_V1_SIZE, sizeof *counts)
            && (!(t > 0.0) || (size_t)counts->size >= offsetof(polvis_sanity_counts, dark)
                                                       + sizeof counts->dark));
}

/* causes, if given, holds only cause codes (the contract of the shade calls: INVALID_ARGUMENT, nothing
 * written). The causes are polvis_reduce's, computed once per batch and only read by the shades; this
 * one pass over them costs about 0.3 ns a pixel. */
static int polvis__causes_ok(const uint8_t *causes, size_t px)
{
    size_t p;
    if (causes != NULL)
        for (p = 0; p < px; p++)
            if (causes[p] >= POLVIS_SANITY_CAUSE_COUNT)
                return 0;
    return 1;
}

polvis_result polvis_shade(const polvis_render_params *in, const double *reduced,
                           const uint8_t *causes, uint32_t width, uint32_t rows, uint8_t *rgb8,
                           ptrdiff_t rgb_stride, polvis_sanity_counts *counts)
{
    polvis_render_params full;
    const polvis_render_params *params = &full;
    polvis_result rc;
    uint32_t y;
    size_t px;
    int isa;
    if (in == NULL || reduced == NULL || width == 0 || rows == 0
        || !polvis__rgb_ok(rgb8, rgb_stride, width, rows)
        || !polvis__fits(width, rows, POLVIS_REDUCED_STRIDE, sizeof(double)))
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__render_params_get(in, &full);
    if (rc != POLVIS_OK)
        return rc;
    if (!polvis__counts_ok(counts, params->min_s0))
        return POLVIS_ERR_BAD_PARAM;
    if (params->mode == POLVIS_MODE_SANITY && causes == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    px = (size_t)width * rows;
    if (!polvis__causes_ok(causes, px))
        return POLVIS_ERR_INVALID_ARGUMENT;
    isa = polvis__isa();
    for (y = 0; y < rows; y++) {
        const size_t row = (size_t)y * width;
        polvis__shade_isa(isa, params, reduced + row * POLVIS_REDUCED_STRIDE,
                          causes != NULL ? causes + row : NULL, width,
                          rgb8 + (ptrdiff_t)y * rgb_stride);
    }
    if (counts != NULL && causes != NULL)
        polvis__count(counts, causes, reduced, px, params->min_s0);
    return POLVIS_OK;
}

/* One output of polvis_shade_many, checked as polvis_shade checks its arguments; *full receives the
 * params. */
static polvis_result polvis__output_get(const polvis_shade_output *o, const uint8_t *causes,
                                        uint32_t width, uint32_t rows, polvis_render_params *full)
{
    polvis_result rc;
    if (o == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (!polvis__size_ok(o->size, POLVIS_SHADE_OUTPUT_V1_SIZE, sizeof *o) || o->reserved != 0)
        return POLVIS_ERR_BAD_PARAM;
    if (o->params == NULL || !polvis__rgb_ok(o->rgb8, o->rgb_stride, width, rows))
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__render_params_get(o->params, full);
    if (rc != POLVIS_OK)
        return rc;
    if (full->mode == POLVIS_MODE_SANITY && causes == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    return POLVIS_OK;
}

/* Shades block `it` (records rec, causes cz, the same in soa) into outputs o[0] and the following ones
 * (at most `left`) that have its F and C; returns how many it shaded. */
static size_t polvis__shade_outputs(int isa, const polvis_shade_output *const *o,
                                    const polvis_render_params *full, size_t left,
                                    const polvis__blocks *it, const double *rec, const uint8_t *cz,
                                    polvis__soa *soa)
{
    const int vector = isa != POLVIS__ISA_SCALAR && polvis__vector_mode(&full[0]);
    const polvis_render_params *ps[POLVIS__SAME];
    uint8_t *rgb[POLVIS__SAME];
    size_t run = 0;
    do {
        ps[run] = &full[run];
        rgb[run] = o[run]->rgb8 + (ptrdiff_t)it->y * o[run]->rgb_stride + (size_t)3 * it->x;
        run++;
    } while (vector && run < left && run < POLVIS__SAME && polvis__same_colour(&full[0], &full[run]));
    if (!vector)
        polvis__shade_run(&full[0], rec, cz, it->n, rgb[0]);
    else
        polvis__shade_soa(isa, ps, run, soa, it->n, rgb);
    return run;
}

/* Outputs shaded per call of the fused pass (their params on the stack). */
#define POLVIS__MANY 16

polvis_result polvis_shade_many(const polvis_shade_output *const *outputs, size_t count,
                                const double *reduced, const uint8_t *causes, uint32_t width,
                                uint32_t rows, polvis_sanity_counts *counts)
{
    polvis_render_params full[POLVIS__MANY];
    polvis__soa soa;
    polvis__blocks it;
    polvis_result rc;
    size_t px, j, first, run;
    double floor0 = 0.0;
    int isa;
    if (outputs == NULL || count == 0 || reduced == NULL || width == 0 || rows == 0
        || !polvis__fits(width, rows, POLVIS_REDUCED_STRIDE, sizeof(double)))
        return POLVIS_ERR_INVALID_ARGUMENT;
    for (j = 0; j < count; j++) {
        rc = polvis__output_get(outputs[j], causes, width, rows, &full[0]);
        if (rc != POLVIS_OK)
            return rc;
        if (j == 0)
            floor0 = full[0].min_s0;
        else if (counts != NULL && full[0].min_s0 != floor0)
            return POLVIS_ERR_BAD_PARAM; /* the counts are added once: one noise floor for all */
    }
    if (!polvis__counts_ok(counts, floor0))
        return POLVIS_ERR_BAD_PARAM;
    px = (size_t)width * rows;
    if (!polvis__causes_ok(causes, px))
        return POLVIS_ERR_INVALID_ARGUMENT;
    isa = polvis__isa();
    /* Groups of up to POLVIS__MANY outputs, each group in one pass over the blocks. */
    for (first = 0; first < count; first += POLVIS__MANY) {
        const size_t m = count - first < POLVIS__MANY ? count - first : POLVIS__MANY;
        for (j = 0; j < m; j++)
            (void)polvis__output_get(outputs[first + j], causes, width, rows, &full[j]);
        polvis__blocks_init(&it, width, rows);
        while (polvis__blocks_next(&it)) {
            const double *rec = reduced + it.at * POLVIS_REDUCED_STRIDE;
            const uint8_t *cz = causes != NULL ? causes + it.at : NULL;
            if (isa != POLVIS__ISA_SCALAR)
                polvis__soa_load(rec, it.n, &soa);
            for (j = 0; j < m; j += run)
                run = polvis__shade_outputs(isa, outputs + first + j, full + j, m - j, &it, rec, cz, &soa);
        }
    }
    if (counts != NULL && causes != NULL)
        polvis__count(counts, causes, reduced, px, floor0);
    return POLVIS_OK;
}

polvis_result polvis_render(const polvis_layout *layout, const polvis_render_params *in,
                            const polvis_plane *planes, size_t plane_count, uint32_t width,
                            uint32_t rows, uint8_t *rgb8, ptrdiff_t rgb_stride,
                            polvis_sanity_counts *counts)
{
    double red[POLVIS__BLOCK * POLVIS_REDUCED_STRIDE];
    uint8_t cz[POLVIS__BLOCK], *cause;
    polvis__soa soa;
    polvis_render_params full;
    const polvis_render_params *params = &full;
    polvis__red ctx;
    polvis__blocks it;
    polvis_result rc;
    int isa, direct;
    if (in == NULL || !polvis__rgb_ok(rgb8, rgb_stride, width, rows))
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__check_planes(layout, planes, plane_count, width, rows);
    if (rc != POLVIS_OK)
        return rc;
    rc = polvis__render_params_get(in, &full);
    if (rc != POLVIS_OK)
        return rc;
    if (!polvis__counts_ok(counts, params->min_s0))
        return POLVIS_ERR_BAD_PARAM;
    /* The causes reach the output only in SANITY (spec R12) and the counts: without both, the
     * reduction skips them (and the channels of weights 0 and 0), which changes no reduced value,
     * and a vector form reduces straight into the arrays its shading reads (no records between). */
    cause = params->mode == POLVIS_MODE_SANITY || counts != NULL ? cz : NULL;
    polvis__red_init(&ctx, layout);
    polvis__blocks_init(&it, width, rows);
    isa = polvis__isa();
    direct = cause == NULL && isa != POLVIS__ISA_SCALAR && polvis__vector_mode(params);
    while (polvis__blocks_next(&it)) {
        uint8_t *out = rgb8 + (ptrdiff_t)it.y * rgb_stride + (size_t)3 * it.x;
        if (direct) {
            polvis__reduce_soa_isa(isa, &ctx, planes, it.x, it.y, it.n, &soa);
            polvis__shade_soa(isa, &params, 1, &soa, it.n, &out);
            continue;
        }
        polvis__reduce_block_isa(isa, &ctx, planes, it.x, it.y, it.n, red, cause);
        polvis__shade_isa(isa, params, red, cause, it.n, out);
        if (counts != NULL)
            polvis__count(counts, cz, red, it.n, params->min_s0);
    }
    return POLVIS_OK;
}

/* ---- Automatic exposure (spec R8) ------------------------------------------------------------------ */

static int polvis__sum_ok(const polvis_exposure_sum *sum)
{
    return polvis__size_ok(sum->size, POLVIS_EXPOSURE_SUM_V1_SIZE, sizeof *sum);
}

static void polvis__exposure_run(polvis_exposure_sum *sum, const double *reduced, size_t pixels)
{
    size_t p;
    for (p = 0; p < pixels; p++) {
        const double y = reduced[p * POLVIS_REDUCED_STRIDE + 4];
        if (isfinite(y) && y > 0.0) {
            sum->log_sum += log(y);
            sum->count++;
        }
    }
}

polvis_result polvis_exposure_add_reduced(polvis_exposure_sum *sum, const double *reduced,
                                          size_t pixels)
{
    if (sum == NULL || (reduced == NULL && pixels != 0))
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (pixels > (size_t)-1 / (POLVIS_REDUCED_STRIDE * sizeof(double)))
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (!polvis__sum_ok(sum))
        return POLVIS_ERR_BAD_PARAM;
    polvis__exposure_run(sum, reduced, pixels);
    return POLVIS_OK;
}

polvis_result polvis_exposure_add(polvis_exposure_sum *sum, const polvis_layout *layout,
                                  const polvis_plane *planes, size_t plane_count, uint32_t width,
                                  uint32_t rows)
{
    double red[POLVIS__BLOCK * POLVIS_REDUCED_STRIDE];
    polvis__red ctx;
    polvis__blocks it;
    polvis_result rc;
    int isa;
    if (sum == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    rc = polvis__check_planes(layout, planes, plane_count, width, rows);
    if (rc != POLVIS_OK)
        return rc;
    if (!polvis__sum_ok(sum))
        return POLVIS_ERR_BAD_PARAM;
    polvis__red_init(&ctx, layout);
    polvis__blocks_init(&it, width, rows);
    isa = polvis__isa();
    while (polvis__blocks_next(&it)) {
        polvis__reduce_block_isa(isa, &ctx, planes, it.x, it.y, it.n, red, NULL);
        polvis__exposure_run(sum, red, it.n);
    }
    return POLVIS_OK;
}

polvis_result polvis_exposure_finish(const polvis_exposure_sum *sum, double *exposure)
{
    double k;
    if (sum == NULL || exposure == NULL)
        return POLVIS_ERR_INVALID_ARGUMENT;
    if (!polvis__sum_ok(sum))
        return POLVIS_ERR_BAD_PARAM;
    if (sum->count == 0) {
        *exposure = 1.0;
        return POLVIS_OK;
    }
    if (!isfinite(sum->log_sum))
        return POLVIS_ERR_INVALID_ARGUMENT;
    k = 0.18 / exp(sum->log_sum / (double)sum->count);
    /* Only a geometric mean below ~1e-309 makes k overflow; keep it a usable exposure. */
    if (!isfinite(k))
        k = DBL_MAX;
    *exposure = k;
    return POLVIS_OK;
}
