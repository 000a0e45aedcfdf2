/* budget.c - polvis-c's resource bounds (see budget.h). */
#include "budget.h"

#include "keys.h"
#include "raster.h"

#include <stdio.h>
#include <string.h>

#define MIB (1024.0 * 1024.0)
#define PNG_STATE_BYTES (512ull << 10) /* libpng + zlib deflate state per open PNG, generous */
#define LEGEND_MAX_BYTES (2048ull * 512u * 3u)

static uint64_t sat_add(uint64_t a, uint64_t b)
{
    return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

static uint64_t sat_mul(uint64_t a, uint64_t b)
{
    return (b != 0 && a > UINT64_MAX / b) ? UINT64_MAX : a * b;
}

/* bytes per sample of an OpenEXR pixel type (0 uint, 1 half, 2 float) */
static uint64_t sample_bytes(int t)
{
    return t == 1 ? 2u : 4u;
}

/* Bytes per band in flight: decode buffer, OpenEXRCore's chunk buffers, the render slot. */
static uint64_t per_band(const cli_source *src, const cli_plot *plots, size_t n_plots)
{
    uint64_t px = (uint64_t)src->producer.width * src->producer.band_rows, b = 0, all = 0;
    size_t i;
    b = sat_add(b, src->producer.slot_bytes);
    b = sat_add(b, sat_mul(src->count, sizeof(polvis_plane)));
    if (!src->is_mem && src->pinfo) {
        for (i = 0; i < src->pinfo->channel_count; i++)
            all = sat_add(all, sample_bytes(src->pinfo->channels[i].pixel_type));
        /* OpenEXRCore's unpacked chunk, and the packed one (at most twice as large: cli_exr_stream.c) */
        b = sat_add(b, sat_mul(3u, sat_mul(px, all)));
    }
    b = sat_add(b, sat_mul(px, POLVIS_REDUCED_STRIDE * sizeof(double) + 1u));
    for (i = 0; i < n_plots; i++)
        b = sat_add(b, sat_mul(sat_mul(px, 3u), plots[i].sweep ? plots[i].sweep : 1u));
    return b;
}

uint64_t cli_budget_bytes(const cli_opts *o, const cli_source *src, const cli_plot *plots, size_t n_plots,
                          unsigned threads, uint64_t extra)
{
    uint64_t bands, window, total = CLI_BUDGET_FIXED;
    size_t i;
    if (src->producer.band_rows == 0)
        return total;
    bands = ((uint64_t)src->producer.height + src->producer.band_rows - 1) / src->producer.band_rows;
    window = cli_stream_window(threads);
    if (window > bands)
        window = bands;
    total = sat_add(total, sat_mul(window, per_band(src, plots, n_plots)));
    for (i = 0; i < n_plots; i++) {
        uint64_t w = (uint64_t)src->width * (plots[i].sweep ? plots[i].sweep : 1u) + (o->legend ? 2048u : 0u);
        uint64_t out = PNG_STATE_BYTES + sat_mul(w, 3u * 3u);             /* rows of libpng, our row buffer */
        if (o->label)
            out = sat_add(out, sat_mul(w, 3u * CLI_LABEL_HEIGHT));
        if (o->legend)
            out = sat_add(out, LEGEND_MAX_BYTES);
        if (plots[i].want_tile)
            out = sat_add(out, (uint64_t)SHEET_TILE_MAX * SHEET_TILE_MAX * 3u + SHEET_TILE_MAX * 3u * 8u);
        total = sat_add(total, out);
    }
    total = sat_add(total, extra);
    return total;
}

/* The size of plot i's PNG: the plot (times the sweep), the legend on the right, the label on top. */
static int png_size(const cli_opts *o, const cli_source *src, const cli_plot *pl, uint64_t *w, uint64_t *h)
{
    *w = (uint64_t)src->width * (pl->sweep ? pl->sweep : 1u);
    *h = src->height;
    if (o->legend && !pl->is_filter) {
        cli_rgb8 key;
        uint32_t lh = src->height < 64 ? 64 : (src->height > 512 ? 512 : src->height);
        memset(&key, 0, sizeof key);
        if (cli_legend(pl->mode, pl->overlay, CLI_LEGEND_GREY, lh, &key) != 0)
            return -1;
        *w += key.width;
        if (key.height > *h)
            *h = key.height;
        cli_rgb8_free(&key);
    }
    if (o->label)
        *h += CLI_LABEL_HEIGHT;
    return 0;
}

int cli_budget_check(const cli_opts *o, const cli_source *src, const cli_plot *plots, size_t n_plots,
                     uint64_t extra, unsigned *threads)
{
    uint64_t need, w, h;
    unsigned t;
    size_t i;

    for (i = 0; i < n_plots; i++) {
        if (png_size(o, src, &plots[i], &w, &h) != 0) {
            tool_error(src->label, "out of memory");
            return TOOL_EXIT_INTERNAL;
        }
        if (w > CLI_PNG_MAX_SIDE || h > CLI_PNG_MAX_SIDE) {
            tool_error(src->label, "the output PNG would be %llux%llu pixels: libpng writes at most %u pixels "
                       "per side (a limit of the PNG library, not an option)", (unsigned long long)w,
                       (unsigned long long)h, CLI_PNG_MAX_SIDE);
            return TOOL_EXIT_INPUT;
        }
    }
    for (t = o->threads ? o->threads : 1u; t >= 1; t--) {
        need = cli_budget_bytes(o, src, plots, n_plots, t, extra);
        if (need <= o->max_memory) {
            *threads = t;
            return 0;
        }
        if (t == 1)
            break;
        if (t > 64)
            t = 65; /* the next try is 64: no need to step through 1024 counts one by one */
    }
    need = cli_budget_bytes(o, src, plots, n_plots, 1, extra);
    tool_error(src->label, "needs about %.0f MiB of memory (%lux%lu pixels, %lu channels, bands of %lu rows), "
               "more than the limit of %.0f MiB (--max-memory; raise it with --max-memory %lluM)",
               (double)need / MIB, (unsigned long)src->width, (unsigned long)src->height,
               (unsigned long)src->count, (unsigned long)src->producer.band_rows, (double)o->max_memory / MIB,
               (unsigned long long)((need + (1u << 20) - 1) >> 20));
    return TOOL_EXIT_INPUT;
}
