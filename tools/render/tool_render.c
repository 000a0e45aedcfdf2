/* tool_render.c - the plan of a render (see tool_render.h): the plots grouped by kind, where the shading
 * runs and the sub-band's rows, each plot's shading parameters, what the plan holds in memory. The band
 * callbacks and the passes are tool_render_bands.c. */
#include "tool_render.h"

#include "tool_budget.h"
#include "tool_status.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { REDUCED_BYTES = POLVIS_REDUCED_STRIDE * sizeof(double) };
#define SUB_BAND_BYTES (512u << 10) /* a sub-band's reduced records and RGB rows: about this much */

/* 1 when plots[0..n) are shaded in the sinks (their RGB rows would be larger than the reduced records). */
static int shade_in_sinks(const tool_render_plot *plots, size_t n)
{
    size_t i, shaded = 0;
    for (i = 0; i < n; i++)
        shaded += !plots[i].pic.is_filter;
    return shaded * 3u > REDUCED_BYTES + 1u;
}

/* The rows of a sub-band for a source `width` pixels wide in bands of band_rows rows. */
static uint32_t sub_rows(uint32_t width, uint32_t band_rows)
{
    uint64_t per_row = (uint64_t)(width ? width : 1u) * (REDUCED_BYTES + 4u);
    uint64_t r = (SUB_BAND_BYTES + per_row - 1) / per_row;
    return r < 1 ? 1u : r > band_rows ? band_rows : (uint32_t)r;
}

/* The two modes of an AoLP wheel (spec 21), which polvis_shade_many shades from one wheel colour per
 * block when they are in one group. */
static int is_wheel(uint32_t mode)
{
    return mode == POLVIS_MODE_AOLP || mode == POLVIS_MODE_AOLP_DOLP;
}

void tool_render_init(tool_render *R)
{
    memset(R, 0, sizeof *R);
    polvis_exposure_sum_init(&R->esum);
    tool_render_stats_init(&R->stats);
}

int tool_render_plan(tool_render *R)
{
    uint32_t w = R->producer->width;
    size_t i;
    R->shade_in_sinks = shade_in_sinks(R->plots, R->n_plots);
    R->sub_rows = sub_rows(w, R->producer->band_rows ? R->producer->band_rows : 1u);
    R->groups = calloc(R->n_plots + 1, sizeof *R->groups);
    if (!R->groups)
        return TOOL_EXIT_INTERNAL;
    for (i = 0; i < R->n_plots; i++) {
        const tool_plot *p = &R->plots[i].pic, *q = i ? &R->plots[i - 1].pic : NULL;
        tool_render_group *g = R->n_groups ? &R->groups[R->n_groups - 1] : NULL;
        if (g && g->shaded && !p->is_filter && (q->mode == p->mode || (is_wheel(q->mode) && is_wheel(p->mode)))
            && q->raw == p->raw) {
            g->count++;
            continue;
        }
        g = &R->groups[R->n_groups++];
        g->first = i;
        g->count = 1;
        g->shaded = !p->is_filter;
    }
    for (i = 0; R->shade_in_sinks && i < R->n_groups; i++) {
        tool_render_group *g = &R->groups[i];
        if (g->shaded && !(g->buf = malloc((size_t)R->sub_rows * w * 3 * g->count + 1)))
            return TOOL_EXIT_INTERNAL;
    }
    return 0;
}

int tool_render_params(tool_render *R, char *err, size_t err_size)
{
    size_t i;
    for (i = 0; i < R->n_plots; i++) {
        tool_render_plot *pl = &R->plots[i];
        if (pl->pic.is_filter) {
            pl->fparams.exposure = R->k;
            continue;
        }
        polvis_render_params_init(&pl->params);
        pl->params.mode = pl->pic.mode;
        pl->params.overlay = pl->pic.overlay;
        pl->params.exposure = R->k;
        pl->params.flags = pl->pic.raw ? POLVIS_RENDER_RAW : 0u;
        tool_look_apply(&pl->pic.look, pl->pic.mode, &pl->params);
        if (polvis_render_params_check(&pl->params) != POLVIS_OK) {
            snprintf(err, err_size, "internal error: bad render parameters");
            return TOOL_EXIT_INTERNAL;
        }
    }
    return 0;
}

void tool_render_free(tool_render *R)
{
    size_t i;
    for (i = 0; R->plots && i < R->n_plots; i++)
        tool_plot_free(&R->plots[i].pic);
    free(R->plots);
    R->plots = NULL;
    R->n_plots = 0;
    for (i = 0; R->groups && i < R->n_groups; i++)
        free(R->groups[i].buf);
    free(R->groups);
    R->groups = NULL;
    R->n_groups = 0;
}

void tool_render_memory(const tool_render_plot *plots, size_t n, uint32_t width, uint32_t band_rows,
                        uint64_t *per_band, uint64_t *once)
{
    uint64_t w = width, px = w * band_rows, b = 0, shaded = 0;
    int sinks = shade_in_sinks(plots, n);
    uint64_t sub = w * sub_rows(width, band_rows);
    uint64_t records = sinks ? px : sub;
    size_t i;
    b = tool_sat_add(tool_sat_mul(records, REDUCED_BYTES), px + sub);
    for (i = 0; i < n; i++) {
        shaded += !plots[i].pic.is_filter;
        if (!sinks || plots[i].pic.is_filter)
            b = tool_sat_add(b, tool_sat_mul(tool_sat_mul(px, 3u), plots[i].pic.sweep ? plots[i].pic.sweep : 1u));
    }
    *per_band = b;
    *once = sinks ? tool_sat_mul(tool_sat_mul(shaded, 3u * w), sub_rows(width, band_rows)) : 0;
}
