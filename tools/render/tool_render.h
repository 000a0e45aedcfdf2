/* tool_render.h - the plots of a source rendered band by band (tools/render): what each plot needs (its
 * output, tools/draw/tool_plot.h; libpolvis's shading or filter parameters), the plan of a render (the
 * plots grouped, where the shading runs), its two passes over the bands of a tool_producer (tool_stream.h)
 * and the statistics summed on the way (tool_render_stats.h). The caller plans the plots (kinds,
 * compositions, looks, paths) and opens them (tool_plot_begin, with its text chunks); pass 2 finishes
 * them (tool_plot_finish) and the caller publishes them.
 *
 * How a band is shaded depends on how many plots are shaded from it (tool_render_plan):
 *   - few (their RGB rows are smaller than the reduced records): the work step reduces the band in
 *     sub-bands of sub_rows rows (a small buffer) and shades every plot into the band's RGB rows;
 *     the sinks only hand the rows to the plots;
 *   - many (polvis-c --all): the work step reduces the whole band; each sink (a group: the compositions
 *     of one kind, or of both AoLP kinds, which then share each block's wheel colours) shades its
 *     plots sub-band by sub-band into a small buffer of its own and hands those rows to the plots, so
 *     no band holds every plot's rows.
 * The filter images (spec 16) are made from the band's channels in the work step either way. The bytes
 * are the same both ways (every pixel is reduced and shaded on its own). */
#ifndef TOOL_RENDER_H
#define TOOL_RENDER_H
#include <stddef.h>
#include <stdint.h>

#include "polvis.h"
#include "tool_plot.h"
#include "tool_render_stats.h"
#include "tool_stream.h"

/* One output of a render: the PNG being composed and how its rows are made. */
typedef struct tool_render_plot {
    tool_plot pic;                 /* kind, composition, file and composed rows (tools/draw/tool_plot.h) */
    polvis_render_params params;   /* a plot: its shading (polvis_shade_many; tool_render_params) */
    polvis_filter_params fparams;  /* a filter image (spec 16): polvis_filter_render (set by the caller) */
    int failed;                    /* set by this plot's sink (one thread at a time), read after the stream */
    const char *caption;           /* its contact sheet caption; NULL: "<mode>[ raw] - <composition>" */
} tool_render_plot;

/* Plots shaded together and written by one sink: plots[first .. first + count) of one kind (its
 * compositions) or of the two AoLP kinds, or one filter image. */
typedef struct tool_render_group {
    size_t first, count;
    int shaded;   /* shaded from the reduced pixels (not a filter image) */
    uint8_t *buf; /* shading in the sink: sub_rows rows of each of its plots */
} tool_render_group;

typedef struct tool_render {
    /* set by the caller */
    const tool_producer *producer; /* the bands */
    const polvis_layout *layout;   /* the producer's channels: count of them */
    size_t count;
    tool_render_plot *plots;       /* malloc'd, n_plots of them; freed by tool_render_free */
    size_t n_plots;
    double k;                      /* the exposure (pass 1 sets it by spec R8) */
    double min_s0;                 /* > 0: the noise floor of the statistics' DARK count (spec 24.1) */
    int want_dop;                  /* the DOP mean and histogram of the statistics */
    /* set by tool_render_plan: how the bands are shaded (above) */
    int shade_in_sinks;
    uint32_t sub_rows;
    size_t n_groups;
    tool_render_group *groups;
    /* the sums of the passes (sink 0, in band order) */
    int pass;                      /* 1: exposure, 2: render */
    polvis_exposure_sum esum;
    tool_render_stats stats;
} tool_render;

/* Zeroes *R and starts its sums. */
void tool_render_init(tool_render *R);
/* The groups of R's plots and the way of shading. 0 or TOOL_EXIT_INTERNAL (out of memory). */
int tool_render_plan(tool_render *R);
/* Each plot's shading parameters (not a filter image's) from its kind, composition, --raw and looks at
 * R->k, and each filter image's exposure. 0 or TOOL_EXIT_INTERNAL (err: bad parameters). */
int tool_render_params(tool_render *R, char *err, size_t err_size);
/* Pass 1: the exposure k of spec R8 from Y (bands in row order); 1 when it is undefined. */
int tool_render_exposure(tool_render *R, unsigned threads, char *err, size_t err_size);
/* Pass 2: every band reduced once, shaded into every plot (opened by the caller), the statistics summed;
 * each plot's file finished after its last band, on its sink's thread (tool_plot_finish: flushed,
 * synced, closed, still a temporary file). 0 or an exit status with err set (a plot whose sink or
 * finish failed has `failed` set). */
int tool_render_bands(tool_render *R, unsigned threads, char *err, size_t err_size);
/* The plots (tool_plot_free) and the groups freed. */
void tool_render_free(tool_render *R);

/* The bytes a render of plots[0..n) of a source `width` pixels wide in bands of band_rows rows holds:
 * per band in flight (*per_band: the reduced records of the band or of a sub-band, its causes and a
 * sub-band's copy for the noise floor, the rows of the plots the work step makes) and once (*once: the
 * sub-band rows of the groups that shade in the sinks). Computes only. */
void tool_render_memory(const tool_render_plot *plots, size_t n, uint32_t width, uint32_t band_rows,
                        uint64_t *per_band, uint64_t *once);

#endif
