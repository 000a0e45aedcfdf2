/* tool_plot.c - one output PNG of the tools (see tool_plot.h): the body rows beside the legend, the
 * label strip, the streamed contact sheet tile. */
#include "tool_plot.h"

#include "tool_font.h"
#include "tool_keys.h"
#include "tool_kinds.h"
#include "tool_budget.h"
#include "tool_status.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LEGEND_MAX_W 2048u                        /* the widest colour key */
#define LEGEND_MAX_BYTES (LEGEND_MAX_W * 512ull * 3u) /* and its pixels, at most 512 rows */

/* body row j of a composed plot: plot row (or NULL = black) and legend row */
static int plot_emit_body_row(tool_plot *pl, const uint8_t *plot_row, char *err, size_t err_size)
{
    uint32_t j = pl->body_rows_done;
    memset(pl->rowbuf, 0, (size_t)pl->total_w * 3);
    if (plot_row)
        memcpy(pl->rowbuf, plot_row, (size_t)pl->plot_w * 3);
    if (pl->has_legend && j >= pl->legend_y0 && j < pl->legend_y0 + pl->legend.height)
        memcpy(pl->rowbuf + (size_t)pl->plot_w * 3,
               pl->legend.pixels + (size_t)(j - pl->legend_y0) * pl->legend.width * 3,
               (size_t)pl->legend.width * 3);
    pl->body_rows_done++;
    return tool_png_rows(pl->png, pl->rowbuf, 0, 1, err, err_size);
}

/* The contact sheet tile, built row by row (never a group of full rows in memory): tile row Y is the
 * rounded mean ((sum + n/2) / n, as tool_rgb8_shrink) of the factor x factor blocks of plot rows
 * [Y * factor, (Y + 1) * factor), a short last group padded by repeating its last row. pl->acc holds
 * the per-column sums of the group being built: 3 * tile width uint64, at most 12 KiB. The rows of a
 * group that come in one call are summed byte column by byte column first (16-bit sums of a run of
 * columns on the stack: a loop the compiler vectorises), then into pl->acc once: the same sums. */
enum { TILE_RUN_PX = 1024, TILE_VSUM_MAX = 257 }; /* the columns of a run; 257 rows of 255: 65535 */
static void plot_tile_add_row(tool_plot *pl, const uint8_t *row, uint32_t w, uint32_t times)
{
    uint32_t x0, x;
    uint64_t *a = pl->acc;
    for (x0 = 0; x0 < w; x0 += pl->factor, a += 3) { /* the columns of tile column x0 / factor */
        uint32_t x1 = w - x0 < pl->factor ? w : x0 + pl->factor, s0 = 0, s1 = 0, s2 = 0;
        for (x = x0; x < x1; x++) { /* factor <= 2^16 columns of 255 each: no overflow */
            s0 += row[3 * (size_t)x];
            s1 += row[3 * (size_t)x + 1];
            s2 += row[3 * (size_t)x + 2];
        }
        a[0] += (uint64_t)s0 * times;
        a[1] += (uint64_t)s1 * times;
        a[2] += (uint64_t)s2 * times;
    }
}

/* v[i] += r[i] for i < n, in blocks of a fixed length (vectorised at -O2: restrict parameters). */
static void plot_tile_add_bytes(uint16_t *restrict v, const uint8_t *restrict r, size_t n)
{
    enum { BLOCK = 32 };
    size_t i, k;
    for (i = 0; i + BLOCK <= n; i += BLOCK)
        for (k = 0; k < BLOCK; k++)
            v[i + k] = (uint16_t)(v[i + k] + r[i + k]);
    for (; i < n; i++)
        v[i] = (uint16_t)(v[i] + r[i]);
}

/* n rows (row stride 3 * w) of one group added to its sums: by runs of whole tile columns, each run's
 * n rows summed column by column into v, then v's tile columns into pl->acc. A factor over
 * TILE_VSUM_MAX or one row: row by row. */
static void plot_tile_add_rows(tool_plot *pl, const uint8_t *rows, uint32_t w, uint32_t n)
{
    uint16_t v[3 * TILE_RUN_PX];
    uint32_t f = pl->factor, run = f <= TILE_VSUM_MAX ? TILE_RUN_PX / f * f : 0, x0, x, k;
    uint64_t *a = pl->acc;
    if (n == 1 || run == 0) {
        for (k = 0; k < n; k++)
            plot_tile_add_row(pl, rows + (size_t)k * w * 3, w, 1);
        return;
    }
    for (x0 = 0; x0 < w; x0 += run) {
        uint32_t nx = w - x0 < run ? w - x0 : run;
        memset(v, 0, (size_t)nx * 3 * sizeof *v);
        for (k = 0; k < n; k++)
            plot_tile_add_bytes(v, rows + ((size_t)k * w + x0) * 3, (size_t)nx * 3);
        for (x = 0; x < nx; x += f, a += 3) { /* the tile columns of the run */
            uint32_t x1 = nx - x < f ? nx : x + f, s0 = 0, s1 = 0, s2 = 0, i;
            for (i = x; i < x1; i++) { /* at most 257 columns of 65535 each: no overflow */
                s0 += v[3 * (size_t)i];
                s1 += v[3 * (size_t)i + 1];
                s2 += v[3 * (size_t)i + 2];
            }
            a[0] += s0;
            a[1] += s1;
            a[2] += s2;
        }
    }
}

static int plot_tile_group(tool_plot *pl, const uint8_t *last_row, uint32_t w, char *err, size_t err_size)
{
    uint8_t o[3 * TOOL_SHEET_TILE_MAX];
    uint32_t X, ow = pl->acc_w;
    if (pl->group_rows < pl->factor)
        plot_tile_add_row(pl, last_row, w, pl->factor - pl->group_rows);
    if (!pl->tile.row) {
        uint32_t th = (uint32_t)(((uint64_t)pl->plot_h + pl->factor - 1) / pl->factor);
        if (ow > TOOL_SHEET_TILE_MAX || tool_tile_begin(&pl->tile, ow, th) != 0) {
            snprintf(err, err_size, "out of memory (contact sheet)");
            return TOOL_EXIT_INTERNAL;
        }
    }
    for (X = 0; X < ow; X++) {
        uint32_t x1 = (X + 1) * pl->factor < w ? (X + 1) * pl->factor : w;
        uint64_t cnt = (uint64_t)(x1 - X * pl->factor) * pl->factor;
        int c;
        for (c = 0; c < 3; c++)
            o[3 * (size_t)X + c] = (uint8_t)((pl->acc[3 * (size_t)X + c] + cnt / 2) / cnt);
    }
    if (tool_tile_add_row(&pl->tile, o) != 0) {
        snprintf(err, err_size, "out of memory (contact sheet)");
        return TOOL_EXIT_INTERNAL;
    }
    memset(pl->acc, 0, (size_t)ow * 3 * sizeof *pl->acc);
    pl->group_rows = 0;
    return 0;
}
/* The rows of one band to one plot's PNG (and to its contact sheet tile). */
int tool_plot_band(tool_plot *pl, const uint8_t *rgb, const tool_band *b, uint32_t w, char *err, size_t err_size)
{
    int st;
    {
        uint32_t r, n;
        if (!pl->png) {
            /* a tile only: no file */
        } else if (!pl->has_legend && pl->total_w == w && pl->body_h == pl->plot_h) {
            st = tool_png_rows(pl->png, rgb, (ptrdiff_t)w * 3, b->rows, err, err_size);
            if (st)
                return st;
            pl->body_rows_done += b->rows;
        } else {
            for (r = 0; r < b->rows; r++) {
                while (pl->body_rows_done < pl->plot_y0) {
                    st = plot_emit_body_row(pl, NULL, err, err_size);
                    if (st)
                        return st;
                }
                st = plot_emit_body_row(pl, rgb + (size_t)r * w * 3, err, err_size);
                if (st)
                    return st;
            }
        }
        if (pl->want_tile) {
            for (r = 0; r < b->rows; r += n) { /* the rows of the group being built in this band */
                n = b->rows - r < pl->factor - pl->group_rows ? b->rows - r : pl->factor - pl->group_rows;
                plot_tile_add_rows(pl, rgb + (size_t)r * w * 3, w, n);
                pl->group_rows += n;
                if (pl->group_rows == pl->factor) {
                    st = plot_tile_group(pl, rgb + (size_t)(r + n - 1) * w * 3, w, err, err_size);
                    if (st)
                        return st;
                }
            }
            if (b->y0 + b->rows == pl->plot_h && pl->group_rows > 0) {
                st = plot_tile_group(pl, rgb + (size_t)(b->rows - 1) * w * 3, w, err, err_size);
                if (st)
                    return st;
            }
        }
    }
    return 0;
}

uint32_t tool_plot_width(const tool_plot *pl, uint32_t src_width)
{
    return pl->sweep ? src_width * pl->sweep : src_width;
}

void tool_plot_free(tool_plot *pl)
{
    tool_png_destroy(pl->png);
    pl->png = NULL;
    if (pl->opened)
        tool_output_abort(&pl->out);
    pl->opened = 0;
    tool_rgb8_free(&pl->legend);
    tool_rgb8_free(&pl->label);
    tool_tile_free(&pl->tile);
    free(pl->rowbuf);
    free(pl->acc);
    free(pl->path);
    memset(pl, 0, sizeof *pl);
}

int tool_plot_legend(const tool_plot *pl, uint32_t src_h, tool_rgb8 *key)
{
    uint32_t lh = src_h < 64 ? 64 : (src_h > 512 ? 512 : src_h);
    return tool_legend_look(pl->mode, pl->overlay, &pl->look, TOOL_LEGEND_GREY, lh, key);
}

/* --legend: the colour key right of the plot, both centred vertically in the body. */
static int plot_add_legend(tool_plot *pl, uint32_t h, char *err, size_t err_size)
{
    if (tool_plot_legend(pl, h, &pl->legend) != 0) {
        snprintf(err, err_size, "out of memory (legend)");
        return TOOL_EXIT_INTERNAL;
    }
    pl->has_legend = 1;
    pl->total_w = pl->plot_w + pl->legend.width;
    pl->body_h = h > pl->legend.height ? h : pl->legend.height;
    pl->plot_y0 = (pl->body_h - h) / 2;
    pl->legend_y0 = (pl->body_h - pl->legend.height) / 2;
    return 0;
}

/* The label's words for the look of spec 1.2 the kind takes: " - cyclic wheel", " - cb palette",
 * " - min S0 0.05" (empty for the defaults but the wheel, which an AoLP plot always names). */
static void look_words(const tool_plot *pl, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    if (tool_kind_takes(pl->mode, TOOL_LOOK_WHEEL))
        n += (size_t)snprintf(buf + n, size - n, " - %s wheel", polvis_wheel_name(pl->look.wheel));
    if (n < size && tool_kind_takes(pl->mode, TOOL_LOOK_PALETTE) && pl->look.palette != POLVIS_PALETTE_STANDARD)
        n += (size_t)snprintf(buf + n, size - n, " - %s palette", polvis_palette_name(pl->look.palette));
    if (n < size && tool_kind_takes(pl->mode, TOOL_LOOK_FLOOR) && pl->look.min_s0 > 0.0)
        snprintf(buf + n, size - n, " - min S0 %.6g", pl->look.min_s0);
}

/* --label: the strip on top, as wide as the body; the text names the plot and the spec version. */
static int plot_add_label(tool_plot *pl, char *err, size_t err_size)
{
    char text_buf[200], look[96];
    const tool_kind *m = tool_kind_of(pl->mode);
    const tool_composition *c = tool_composition_of(pl->overlay);
    look_words(pl, look, sizeof look);
    if (pl->is_filter)
        snprintf(text_buf, sizeof text_buf, "%s%s%s - polvis spec %s", m ? m->title : "?",
                 pl->filter_text[0] ? " " : "", pl->filter_text, polvis_spec_version_string());
    else
        snprintf(text_buf, sizeof text_buf, "%s%s - %s%s - polvis spec %s", m && m->title ? m->title : "?",
                 pl->raw ? " (raw)" : "", c ? c->title : "?", look, polvis_spec_version_string());
    if (tool_label_strip(pl->total_w, text_buf, &pl->label) != 0) {
        snprintf(err, err_size, "out of memory (label)");
        return TOOL_EXIT_INTERNAL;
    }
    pl->has_label = 1;
    pl->total_h += pl->label.height;
    return 0;
}

/* The buffers of the streaming: a composed row (legend or label), and the tile's column sums. */
static int plot_alloc_buffers(tool_plot *pl, uint32_t w, uint32_t h, char *err, size_t err_size)
{
    if (pl->has_legend || pl->has_label) {
        pl->rowbuf = malloc((size_t)pl->total_w * 3);
        if (!pl->rowbuf) {
            snprintf(err, err_size, "out of memory");
            return TOOL_EXIT_INTERNAL;
        }
    }
    if (pl->want_tile) {
        uint32_t fw = (w + TOOL_SHEET_TILE_MAX - 1) / TOOL_SHEET_TILE_MAX, fh = (h + TOOL_SHEET_TILE_MAX - 1) / TOOL_SHEET_TILE_MAX;
        pl->factor = fw > fh ? fw : fh;
        if (pl->factor < 1)
            pl->factor = 1;
        pl->acc_w = (uint32_t)(((uint64_t)w + pl->factor - 1) / pl->factor);
        pl->acc = calloc((size_t)pl->acc_w * 3, sizeof *pl->acc);
        if (!pl->acc) {
            snprintf(err, err_size, "out of memory");
            return TOOL_EXIT_INTERNAL;
        }
    }
    return 0;
}

/* Opens the output (a temporary file), writes the PNG header and the label strip. */
static int plot_open_png(tool_plot *pl, const tool_png_text *text, size_t nt, char *err, size_t err_size)
{
    uint32_t r;
    int st;
    if (!pl->path) /* a contact sheet tile only */
        return 0;
    st = tool_output_open(&pl->out, pl->path, err, err_size);
    if (st)
        return st;
    pl->opened = 1;
    st = tool_png_begin(&pl->png, pl->out.fp, pl->total_w, pl->total_h, text, nt, err, err_size);
    if (st)
        return st;
    if (pl->has_label)
        for (r = 0; r < pl->label.height; r++) {
            st = tool_png_rows(pl->png, pl->label.pixels + (size_t)r * pl->label.width * 3, 0, 1, err, err_size);
            if (st)
                return st;
        }
    return 0;
}

int tool_plot_begin(tool_plot *pl, uint32_t src_w, uint32_t src_h, int legend, int label,
                    const tool_png_text *text, size_t text_count, char *err, size_t err_size)
{
    uint32_t w = tool_plot_width(pl, src_w), h = src_h;
    int st = 0;

    pl->plot_w = w;
    pl->plot_h = h;
    pl->body_h = h;
    pl->total_w = w;
    if (legend && !pl->is_filter && pl->path) /* a filter image is an image: it has no colour key */
        st = plot_add_legend(pl, h, err, err_size);
    pl->total_h = pl->body_h;
    if (!st && label && pl->path)
        st = plot_add_label(pl, err, err_size);
    if (!st)
        st = plot_alloc_buffers(pl, w, h, err, err_size);
    if (st)
        return st;
    return plot_open_png(pl, text, text_count, err, err_size);
}

int tool_plot_finish(tool_plot *pl, char *err, size_t err_size)
{
    int st;
    if (!pl->png) /* a tile only */
        return 0;
    if (pl->rowbuf)
        while (pl->body_rows_done < pl->body_h) {
            st = plot_emit_body_row(pl, NULL, err, err_size);
            if (st)
                return st;
        }
    st = tool_png_end(pl->png, err, err_size);
    if (st)
        return st;
    tool_png_destroy(pl->png);
    pl->png = NULL;
    return tool_output_finish(&pl->out, err, err_size); /* pl->opened: tool_plot_free removes it */
}

int tool_plot_publish(tool_plot *pl, char *err, size_t err_size)
{
    int st = tool_output_publish(&pl->out, err, err_size);
    pl->opened = 0;
    return st;
}

uint64_t tool_plot_memory(const tool_plot *pl, uint32_t src_w, int legend, int label, uint64_t *png_w)
{
    uint64_t w = (uint64_t)src_w * (pl->sweep ? pl->sweep : 1u) + (legend ? LEGEND_MAX_W : 0u);
    uint64_t out = tool_sat_add(TOOL_PNG_STATE_BYTES, tool_sat_mul(w, 3u * 3u)); /* libpng's rows, ours */
    if (label)
        out = tool_sat_add(out, tool_sat_mul(w, 3u * TOOL_LABEL_HEIGHT));
    if (legend)
        out = tool_sat_add(out, LEGEND_MAX_BYTES);
    if (pl->want_tile) /* the tile (held deflated: at most its raw bytes, and the stream), its column sums */
        out = tool_sat_add(out, (uint64_t)TOOL_SHEET_TILE_MAX * TOOL_SHEET_TILE_MAX * 3u + TOOL_SHEET_TILE_MAX * 24u +
                                    TOOL_TILE_STATE_BYTES);
    *png_w = w;
    return out;
}
