/* tool_plot.h - one output PNG of the tools (tools/draw): a plot's rows as they stream in, with an
 * optional label strip on top (--label) and colour key on the right (--legend), written through
 * tool_output and the PNG writer, and the downscaled tile of the contact sheet built on the way. The
 * caller makes the rows (polvis-c: polvis_shade_many or polvis_filter_render per band) and the text
 * chunks (tool_r13.h). */
#ifndef TOOL_PLOT_H
#define TOOL_PLOT_H
#include <stddef.h>
#include <stdint.h>

#include "tool_kinds.h"
#include "tool_output.h"
#include "tool_png.h"
#include "tool_raster.h"
#include "tool_stream.h"
#include "tool_tile.h"

#define TOOL_SHEET_TILE_MAX 512u /* the longest side of a contact sheet tile */

typedef struct tool_plot {
    uint32_t mode, overlay;  /* the kind (tool_kinds.h) and the composition (POLVIS_OVERLAY_*) */
    int is_filter;           /* a filter image (spec 16): no colour key; its label names the filter */
    uint32_t sweep;          /* > 0: that many linear angles side by side (16.8); width sweep * W */
    char filter_text[48];    /* polvis:filter (16.9), also in the label */
    int raw;                 /* s1..s3 plotted as k*Sj (the label says "(raw)") */
    tool_look look;          /* spec 1.2: its wheel, palette, noise floor (keys and label; tool_kinds.h) */
    char *path;              /* malloc'd; freed by tool_plot_free; NULL: no file, the tile only */
    int want_tile;           /* build the contact sheet tile */
    tool_output out;
    int opened;
    tool_png *png;
    /* composition: optional label strip on top, optional legend on the right */
    uint32_t plot_w, plot_h, body_h, total_w, total_h;
    uint32_t plot_y0, legend_y0;
    tool_rgb8 legend, label;
    int has_legend, has_label;
    uint8_t *rowbuf;
    uint32_t body_rows_done;
    /* contact sheet tile, accumulated row by row while streaming (memory: O(tile), not O(w * factor)) */
    uint32_t factor;
    uint64_t *acc;           /* per-column sums of the tile row being built (3 * acc_w) */
    uint32_t acc_w;          /* the tile's width: ceil(w / factor) <= TOOL_SHEET_TILE_MAX */
    uint32_t group_rows;     /* plot rows summed into acc so far (< factor) */
    tool_tile tile;          /* held deflated (tool_tile.h) */
} tool_plot;

/* Builds legend (legend != 0, not for a filter image) and label (label != 0) around a plot of the
 * source's src_w x src_h pixels (times the sweep), opens the output and writes the PNG header with the
 * text chunks, and the label strip; without a path only the contact sheet tile is built (no file, no
 * legend, no label). 0 or an exit status with err set. */
int tool_plot_begin(tool_plot *pl, uint32_t src_w, uint32_t src_h, int legend, int label,
                    const tool_png_text *text, size_t text_count, char *err, size_t err_size);
/* The rows of one band (3 * w bytes per row) to the PNG and the tile. */
int tool_plot_band(tool_plot *pl, const uint8_t *rgb, const tool_band *b, uint32_t w, char *err, size_t err_size);
/* Pads the body, ends the PNG and finishes the file (flushed, synced, closed; still a temporary file). */
int tool_plot_finish(tool_plot *pl, char *err, size_t err_size);
/* Renames the finished file into place (tool_output_publish). */
int tool_plot_publish(tool_plot *pl, char *err, size_t err_size);
void tool_plot_free(tool_plot *pl);
/* The width of a plot's image rows: the source width, times the sweep count. */
uint32_t tool_plot_width(const tool_plot *pl, uint32_t src_width);
/* The most bytes the output holds while it is written (the PNG writer's state and rows, the row buffer,
 * the label strip, the legend, the contact sheet tile; not its deflate jobs: tool_png_memory), for a
 * source src_w pixels wide, with --legend and --label as given; *png_w receives the width of its PNG
 * rows (a legend counted at its widest). Computes only. */
uint64_t tool_plot_memory(const tool_plot *pl, uint32_t src_w, int legend, int label, uint64_t *png_w);
/* The colour key of --legend for a plot of a source src_h pixels high (tool_legend at the height the
 * plot uses). 0 or -1 (out of memory; or a kind without a key). */
int tool_plot_legend(const tool_plot *pl, uint32_t src_h, tool_rgb8 *key);

#endif
