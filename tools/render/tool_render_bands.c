/* tool_render_bands.c - the band callbacks of a render (see tool_render.h) and its two passes: per band
 * in flight a slot (reduced records, sanity causes, RGB rows), the work step on the decoding thread
 * (filter images, reduce, shade in sub-bands, the band's statistics) and the sinks in band order (sink 0
 * sums the statistics or, in pass 1, the exposure; sink 1 + g writes group g's plots, shading them first
 * when the sinks shade, and finishes their files after the last band). */
#include "tool_render.h"

#include "tool_status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { REDUCED_BYTES = POLVIS_REDUCED_STRIDE * sizeof(double) };

/* Per in-flight band. */
typedef struct render_slot {
    double *reduced;       /* the band's records (shading in the sinks), or a sub-band's */
    uint8_t *causes;       /* the band's */
    uint8_t **rgb;         /* per plot: the band's rows (filter images; every plot when the work shades) */
    polvis_plane *planes;  /* the band's planes from a sub-band's first row */
    uint8_t *dark;         /* with a noise floor: a sub-band's causes with DARK (band_stats) */
    tool_render_stats stats;
} render_slot;

/* ---- The slots ------------------------------------------------------------------------------------ */

static void slot_free(void *user, void *p)
{
    tool_render *R = user;
    render_slot *s = p;
    size_t i;
    if (!s)
        return;
    if (s->rgb)
        for (i = 0; i < R->n_plots; i++)
            free(s->rgb[i]);
    free(s->rgb);
    free(s->reduced);
    free(s->causes);
    free(s->planes);
    free(s->dark);
    free(s);
}

static void *slot_new(void *user)
{
    tool_render *R = user;
    size_t w = R->producer->width, px = w * R->producer->band_rows;
    render_slot *s = calloc(1, sizeof *s);
    size_t i;
    if (!s)
        return NULL;
    if (R->pass == 1)
        return s;
    s->reduced = malloc((R->shade_in_sinks ? px : w * R->sub_rows) * REDUCED_BYTES);
    s->causes = malloc(px);
    s->rgb = calloc(R->n_plots + 1, sizeof *s->rgb);
    s->planes = calloc(R->count + 1, sizeof *s->planes);
    if (R->min_s0 > 0.0)
        s->dark = malloc(w * R->sub_rows);
    if (!s->reduced || !s->causes || !s->rgb || !s->planes || (R->min_s0 > 0.0 && !s->dark)) {
        slot_free(user, s);
        return NULL;
    }
    for (i = 0; i < R->n_plots; i++) {
        if (R->shade_in_sinks && !R->plots[i].pic.is_filter)
            continue;
        s->rgb[i] = malloc(px * 3 * (R->plots[i].pic.sweep ? R->plots[i].pic.sweep : 1u));
        if (!s->rgb[i]) {
            slot_free(user, s);
            return NULL;
        }
    }
    return s;
}

/* ---- The work step -------------------------------------------------------------------------------- */

/* Plots [first, first + count) that are not filter images shaded from `rows` reduced records (fused,
 * polvis_shade_many: the same bytes as one polvis_shade per plot) into rgb[i] + off (row stride 3w). */
static polvis_result shade_plots(const tool_render *R, size_t first, size_t count, uint8_t *const *rgb, size_t off,
                                 const double *reduced, const uint8_t *causes, uint32_t w, uint32_t rows)
{
    enum { BATCH = 64 };
    polvis_shade_output outs[BATCH];
    const polvis_shade_output *ptrs[BATCH];
    size_t i, n = 0;
    polvis_result r = POLVIS_OK;
    for (i = first; i < first + count && r == POLVIS_OK; i++) {
        const tool_render_plot *pl = &R->plots[i];
        if (pl->pic.is_filter)
            continue;
        polvis_shade_output_init(&outs[n]);
        outs[n].params = &pl->params;
        outs[n].rgb8 = rgb[i - first] + off;
        outs[n].rgb_stride = (ptrdiff_t)w * 3;
        ptrs[n] = &outs[n];
        if (++n == BATCH) {
            r = polvis_shade_many(ptrs, n, reduced, causes, w, rows, NULL);
            n = 0;
        }
    }
    if (r == POLVIS_OK && n)
        r = polvis_shade_many(ptrs, n, reduced, causes, w, rows, NULL);
    return r;
}

/* The filter images (spec 16) of the band, from its planes, per channel; a sweep tile by tile (16.8). */
static int filter_images(const tool_render *R, render_slot *s, const tool_band *b, char *err, size_t err_size)
{
    uint32_t w = R->producer->width;
    size_t i;
    for (i = 0; i < R->n_plots; i++) {
        const tool_render_plot *pl = &R->plots[i];
        uint32_t j, n = pl->pic.sweep ? pl->pic.sweep : 1u;
        polvis_result r = POLVIS_OK;
        if (!pl->pic.is_filter)
            continue;
        for (j = 0; j < n && r == POLVIS_OK; j++) {
            polvis_filter_params fp = pl->fparams;
            if (pl->pic.sweep)
                fp.angle_deg = ((double)j * 180.0) / (double)pl->pic.sweep;
            r = polvis_filter_render(R->layout, &fp, b->planes, R->count, w, b->rows,
                                     s->rgb[i] + (size_t)3 * w * j, (ptrdiff_t)w * 3 * n);
        }
        if (r != POLVIS_OK) {
            snprintf(err, err_size, "internal error: polvis_filter_render: %s", polvis_result_message(r));
            return TOOL_EXIT_INTERNAL;
        }
    }
    return 0;
}

/* The statistics of `px` reduced records and causes, added to the slot's (in pixel order). With a noise
 * floor (spec 24.1) the causes DARK are counted from a copy of the causes, sub-band by sub-band: the sinks
 * may still shade from them, and the shading applies the floor itself. */
static polvis_result band_stats(const tool_render *R, render_slot *s, const double *reduced, const uint8_t *causes,
                                size_t px)
{
    size_t i, j, n, chunk = (size_t)R->sub_rows * R->producer->width;
    for (i = 0; i < px; i += n) {
        const uint8_t *c = causes + i;
        n = px - i < chunk ? px - i : chunk;
        if (s->dark) {
            polvis_result r;
            memcpy(s->dark, c, n);
            r = polvis_dark_causes(R->min_s0, reduced + i * POLVIS_REDUCED_STRIDE, n, s->dark);
            if (r != POLVIS_OK)
                return r;
            c = s->dark;
        }
        for (j = 0; j < n; j++) {
            if (c[j] < POLVIS_SANITY_CAUSE_COUNT)
                s->stats.counts.count[c[j]]++;
            else if (c[j] == POLVIS_SANITY_DARK)
                s->stats.counts.dark++;
            if (R->k * reduced[(i + j) * POLVIS_REDUCED_STRIDE + 4] > 1.0)
                s->stats.clipped++;
        }
    }
    if (R->want_dop)
        tool_dop_stats_add(&s->stats.dop, reduced, px);
    return POLVIS_OK;
}

/* Rows [r0, r0 + rows) of the band reduced into s->reduced at `at` records. */
static polvis_result reduce_rows(const tool_render *R, render_slot *s, const tool_band *b, uint32_t r0, uint32_t rows,
                                 size_t at)
{
    polvis_plane *planes = s->planes;
    uint32_t w = R->producer->width;
    size_t c;
    for (c = 0; c < R->count; c++) {
        planes[c] = b->planes[c];
        if (planes[c].data)
            planes[c].data = (const unsigned char *)planes[c].data + (ptrdiff_t)r0 * planes[c].y_stride;
    }
    return polvis_reduce(R->layout, planes, R->count, w, rows, s->reduced + at * POLVIS_REDUCED_STRIDE,
                         s->causes + (size_t)r0 * w);
}

/* On the decoding thread: the filter images; reduce (the whole band, or sub-band by sub-band, each
 * shaded at once into every plot's rows); the band's statistics. */
static int render_work(void *user, void *p, const tool_band *b, char *err, size_t err_size)
{
    tool_render *R = user;
    render_slot *s = p;
    uint32_t w = R->producer->width, r0, n;
    polvis_result r = POLVIS_OK;
    const char *what = "";
    int st;

    if (R->pass == 1)
        return 0;
    st = filter_images(R, s, b, err, err_size);
    if (st)
        return st;
    tool_render_stats_init(&s->stats);
    for (r0 = 0; r0 < b->rows && r == POLVIS_OK; r0 += n) {
        size_t at = R->shade_in_sinks ? (size_t)r0 * w : 0;
        n = R->shade_in_sinks ? b->rows : (b->rows - r0 < R->sub_rows ? b->rows - r0 : R->sub_rows);
        what = "polvis_reduce";
        r = reduce_rows(R, s, b, r0, n, at);
        if (r == POLVIS_OK && !R->shade_in_sinks) {
            what = "polvis_shade_many";
            r = shade_plots(R, 0, R->n_plots, s->rgb, (size_t)r0 * w * 3, s->reduced, s->causes + (size_t)r0 * w, w, n);
        }
        if (r == POLVIS_OK) {
            what = "polvis_dark_causes";
            r = band_stats(R, s, s->reduced + at * POLVIS_REDUCED_STRIDE, s->causes + (size_t)r0 * w, (size_t)n * w);
        }
    }
    if (r != POLVIS_OK) {
        snprintf(err, err_size, "%s%s: %s", r == POLVIS_ERR_OUT_OF_MEMORY ? "" : "internal error: ", what,
                 polvis_result_message(r));
        return TOOL_EXIT_INTERNAL;
    }
    return 0;
}

/* ---- The sinks ------------------------------------------------------------------------------------ */

/* Group g's rows of the band to its plots: shaded here sub-band by sub-band when the sinks shade. */
static int group_sink(tool_render *R, const tool_render_group *g, render_slot *s, const tool_band *b, char *err, size_t err_size)
{
    uint32_t w = R->producer->width, r0, n;
    size_t i;
    int st = 0;
    if (!R->shade_in_sinks || !g->shaded) {
        for (i = g->first; i < g->first + g->count && !st; i++) {
            tool_render_plot *pl = &R->plots[i];
            st = tool_plot_band(&pl->pic, s->rgb[i], b, tool_plot_width(&pl->pic, w), err, err_size);
            pl->failed = st != 0;
        }
        return st;
    }
    for (r0 = 0; r0 < b->rows && !st; r0 += n) {
        uint8_t *rows[64], **rp = rows;
        tool_band sub = *b;
        polvis_result r;
        n = b->rows - r0 < R->sub_rows ? b->rows - r0 : R->sub_rows;
        if (g->count > 64 && !(rp = malloc(g->count * sizeof *rp))) {
            snprintf(err, err_size, "out of memory");
            return TOOL_EXIT_INTERNAL;
        }
        for (i = 0; i < g->count; i++)
            rp[i] = g->buf + i * (size_t)R->sub_rows * w * 3;
        r = shade_plots(R, g->first, g->count, rp, 0, s->reduced + (size_t)r0 * w * POLVIS_REDUCED_STRIDE,
                        s->causes + (size_t)r0 * w, w, n);
        if (r != POLVIS_OK) {
            snprintf(err, err_size, "internal error: polvis_shade_many: %s", polvis_result_message(r));
            st = TOOL_EXIT_INTERNAL;
        }
        sub.y0 = b->y0 + r0;
        sub.rows = n;
        for (i = 0; i < g->count && !st; i++) {
            tool_render_plot *pl = &R->plots[g->first + i];
            st = tool_plot_band(&pl->pic, rp[i], &sub, w, err, err_size);
            pl->failed = st != 0;
        }
        if (rp != rows)
            free(rp);
    }
    return st;
}

/* After group g's last band: its plots' files finished (synced, still temporary), here on the sink's
 * thread, so that the files' flushes and syncs wait beside the other sinks' work, not one after another
 * after the stream. */
static int group_finish(tool_render *R, const tool_render_group *g, char *err, size_t err_size)
{
    size_t i;
    int st = 0;
    for (i = g->first; i < g->first + g->count && !st; i++) {
        tool_render_plot *pl = &R->plots[i];
        st = tool_plot_finish(&pl->pic, err, err_size);
        pl->failed = st != 0;
    }
    return st;
}

/* In band order: sink 0 sums the statistics (pass 1: the exposure), sink 1 + g writes group g (and
 * finishes its plots after the last band). */
static int render_sink(void *user, size_t sink, void *p, const tool_band *b, char *err, size_t err_size)
{
    tool_render *R = user;
    render_slot *s = p;
    int st;

    if (sink == 0 && R->pass == 1) {
        polvis_result r = polvis_exposure_add(&R->esum, R->layout, b->planes, R->count,
                                              R->producer->width, b->rows);
        if (r != POLVIS_OK) {
            snprintf(err, err_size, "internal error: polvis_exposure_add: %s", polvis_result_message(r));
            return TOOL_EXIT_INTERNAL;
        }
        return 0;
    }
    if (sink == 0) {
        tool_render_stats_merge(&R->stats, &s->stats);
        return 0;
    }
    st = group_sink(R, &R->groups[sink - 1], s, b, err, err_size);
    if (!st && b->y0 + b->rows == R->producer->height)
        st = group_finish(R, &R->groups[sink - 1], err, err_size);
    return st;
}

/* The bands decoded at once in pass 2: one when the plots' rows (3 bytes a pixel each, times a sweep)
 * come to at least half the bytes a pixel decodes to, else as many as threads. The shading, filtering and
 * deflating then take about as long as the decoding, so one decoding thread keeps up while the others run
 * the work steps and the sinks (measured: --all and Mitsuba's 12 plots of a 16-channel PIZ render lose
 * no time); and each thread that decodes holds the reader's chunk buffers (OpenEXRCore: 16 MiB for a
 * 4096 x 32 PIZ chunk of 16 float channels). A producer with no decode buffer is not capped. */
static unsigned render_decoders(const tool_render *R)
{
    uint64_t px = (uint64_t)R->producer->width * R->producer->band_rows, rgb = 0;
    size_t i;
    if (R->pass != 2 || !R->producer->slot_bytes || !px)
        return 0;
    for (i = 0; i < R->n_plots; i++)
        rgb += 3u * (R->plots[i].pic.sweep ? R->plots[i].pic.sweep : 1u);
    return 2u * rgb * px >= R->producer->slot_bytes ? 1u : 0u;
}

static void render_ops(tool_render *R, tool_stream_ops *ops, size_t sink_count)
{
    memset(ops, 0, sizeof *ops);
    ops->user = R;
    ops->sink_count = sink_count;
    ops->slot_new = slot_new;
    ops->slot_free = slot_free;
    ops->work = render_work;
    ops->sink = render_sink;
    ops->planes_in_work = R->pass == 2; /* pass 2 reads them in the work step only (filter images, reduce) */
    ops->decoders = render_decoders(R);
    /* when the sinks shade, the work step (reduce, the filter images) is short beside them: one band at a
     * time in decode and work keeps up, and holds one decode buffer (8 MiB for a band of 4096 x 32
     * pixels of 16 float channels) */
    ops->buffers = R->pass == 2 && R->shade_in_sinks ? 1u : 0u;
    ops->decode_first = ops->buffers == 1u; /* the one buffer's next decode beside the sinks */
}

int tool_render_exposure(tool_render *R, unsigned threads, char *err, size_t err_size)
{
    tool_stream_ops ops;
    int st;
    R->pass = 1;
    render_ops(R, &ops, 1);
    st = tool_stream_run(R->producer, &ops, threads, err, err_size);
    if (st)
        return st;
    if (polvis_exposure_finish(&R->esum, &R->k) != POLVIS_OK || !isfinite(R->k) || !(R->k > 0))
        R->k = 1.0;
    return 0;
}

int tool_render_bands(tool_render *R, unsigned threads, char *err, size_t err_size)
{
    tool_stream_ops ops;
    R->pass = 2;
    render_ops(R, &ops, 1 + R->n_groups);
    return tool_stream_run(R->producer, &ops, threads, err, err_size);
}
