/* render.c - --mode, --all, --outputs and --demo: the outputs of one source, streamed band by band.
 *
 * Pipeline (one straight line per band of rows):
 *   EXR chunk (tool_exr.c) -> polvis_reduce (once per band) -> polvis_shade per output -> PNG rows
 * This file plans the plots from the options (kinds, compositions, filters, looks, paths), opens them
 * with the text chunks of spec R13 and calls the render of tools/render (tool_render.h: the band
 * callbacks, where the shading runs, the statistics). With --exposure auto a first pass computes only Y
 * (spec R8). After the work come the colour keys and the contact sheet of --all (output_set.c, which also
 * publishes the outputs all or none), --stats (stats.c) and the warnings and hints, so that a failure
 * prints exactly one line.
 */
#include "budget.h"
#include "notes.h"
#include "output_set.h"
#include "outputs.h"
#include "source.h"
#include "stats.h"
#include "tool_fmt.h"
#include "tool_r13.h"
#include "tool_render.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct cli_render {
    const cli_opts *o;
    cli_source *src;
    tool_render T;      /* the plots, the plan of their render, the statistics (tools/render) */
    int polar_overlay;  /* a polarisation plot (not sanity) as an overlay (Clarification 15) */
    unsigned threads;   /* o->threads, fewer when the memory budget needs it (budget.h) */
    cli_output_set set; /* --all / --demo: the keys and the sheet, all or none (output_set.c) */
    unsigned char want[CLI_ALL_FILE_COUNT]; /* --outputs: the outputs of the set written */
} cli_render;

/* ---- The plots and their paths ------------------------------------------------------------------------ */

/* A filter image (spec 16; the intensity maps of 23): the filter and its polvis:filter text (16.9; none for
 * an intensity map, 23.2). */
static void set_filter(tool_render_plot *pl, uint32_t mode, uint32_t filter, double angle, uint32_t sweep)
{
    char a[40];
    pl->pic.is_filter = 1;
    pl->pic.mode = mode;
    pl->pic.overlay = POLVIS_OVERLAY_NONE;
    pl->pic.sweep = sweep;
    polvis_filter_params_init(&pl->fparams);
    pl->fparams.filter = mode != TOOL_KIND_POLARISER ? cli_filter_of_kind(mode) : sweep ? POLVIS_FILTER_LINEAR : filter;
    pl->fparams.angle_deg = angle;
    snprintf(a, sizeof a, "%.17g", angle);
    if (mode == TOOL_KIND_INTENSITY)
        snprintf(pl->pic.filter_text, sizeof pl->pic.filter_text, "none");
    else if (mode != TOOL_KIND_POLARISER)
        pl->pic.filter_text[0] = '\0';
    else if (sweep)
        snprintf(pl->pic.filter_text, sizeof pl->pic.filter_text, "sweep:%u", (unsigned)sweep);
    else if (filter == POLVIS_FILTER_LINEAR)
        snprintf(pl->pic.filter_text, sizeof pl->pic.filter_text, "linear:%s", a);
    else
        snprintf(pl->pic.filter_text, sizeof pl->pic.filter_text, "circular:%s",
                 filter == POLVIS_FILTER_CIRCULAR_RIGHT ? "right" : "left");
}

/* Plot i of --all (file i of outputs.h) in DIR: DIR/STEM.<token>.png, with a sheet tile (a filter image
 * captioned by its row); tile_only: the tile alone (--outputs with the sheet but not this plot), no
 * file. */
static int set_plot(const cli_opts *o, tool_render_plot *pl, size_t i, int tile_only, const char *dir, const char *stem)
{
    uint32_t mode, overlay;
    const cli_filter_row *f;
    cli_all_plot(i, &mode, &overlay, &f);
    if (f) {
        set_filter(pl, f->mode, f->filter, f->angle, 0);
        pl->caption = f->caption;
    } else {
        pl->pic.mode = mode;
        pl->pic.overlay = overlay;
        pl->pic.raw = mode >= POLVIS_MODE_S1 && mode <= POLVIS_MODE_S3 ? o->raw : 0; /* s1..s3 take --raw */
    }
    pl->pic.want_tile = 1;
    if (tile_only)
        return 0;
    pl->pic.path = cli_all_path(i, dir, stem);
    return pl->pic.path ? 0 : TOOL_EXIT_INTERNAL;
}

/* The plots of --all / --demo in the order of outputs.h (every mode in every composition, then the spec
 * 1.1 additions: filter images, s1..s3; then those of spec 1.2: aolp, aolp-dolp, the intensity maps), of
 * --outputs (those it names, and every plot as a tile only when it names the sheet) or the one of
 * --mode, each with the looks of spec 1.2 given. */
static int plan_plots(const cli_opts *o, cli_render *R, const char *dir, const char *stem)
{
    size_t i;
    if (o->all || o->demo) {
        if (cli_all_wanted(o, R->want) != 0)
            return TOOL_EXIT_INTERNAL; /* checked by the option already */
        R->T.plots = calloc(CLI_ALL_PLOT_COUNT, sizeof *R->T.plots);
        if (!R->T.plots)
            return TOOL_EXIT_INTERNAL;
        for (i = 0; i < CLI_ALL_PLOT_COUNT; i++)
            if ((R->want[i] || R->want[CLI_ALL_SHEET]) &&
                set_plot(o, &R->T.plots[R->T.n_plots++], i, !R->want[i], dir, stem) != 0)
                return TOOL_EXIT_INTERNAL;
    } else if (o->have_mode && o->output) { /* --stats --mode without -o: no plot */
        R->T.n_plots = 1;
        R->T.plots = calloc(1, sizeof *R->T.plots);
        if (!R->T.plots || !(R->T.plots[0].pic.path = malloc(strlen(o->output) + 1)))
            return TOOL_EXIT_INTERNAL;
        strcpy(R->T.plots[0].pic.path, o->output);
        R->T.plots[0].pic.mode = o->mode;
        R->T.plots[0].pic.overlay = o->have_overlay ? o->overlay : POLVIS_OVERLAY_NONE;
        R->T.plots[0].pic.raw = o->raw;
        if (cli_mode_made(o, TOOL_KIND_FILTER))
            set_filter(&R->T.plots[0], o->mode, o->filter, o->filter_angle, o->sweep);
    }
    for (i = 0; i < R->T.n_plots; i++) {
        R->T.plots[i].pic.look = o->look;
        if (R->T.plots[i].pic.overlay != POLVIS_OVERLAY_NONE && R->T.plots[i].pic.mode != POLVIS_MODE_SANITY)
            R->polar_overlay = 1;
    }
    R->T.want_dop = o->stats || (R->polar_overlay && !o->quiet);
    return tool_render_plan(&R->T);
}

/* ---- The passes ---------------------------------------------------------------------------------- */

/* Pass 1 (--exposure auto): k from Y, bands in row order (spec R8). Then the render parameters. */
static int exposure_and_params(const cli_opts *o, cli_render *R)
{
    char err[512];
    int st = o->exposure_auto ? tool_render_exposure(&R->T, R->threads, err, sizeof err) : 0;
    if (!st)
        st = tool_render_params(&R->T, err, sizeof err);
    if (st)
        tool_error(R->src->label, "%s", err);
    return st;
}

/* A plot's output opened, with the text chunks of spec R13 (the exposure k of pass 1, the layout). */
static int plot_begin(const cli_opts *o, const cli_render *R, tool_render_plot *pl, char *err, size_t err_size)
{
    char software[64];
    tool_r13 m;
    tool_r13_text t;
    memset(&m, 0, sizeof m);
    snprintf(software, sizeof software, PROG " %s", CLI_VERSION);
    m.kind = pl->pic.mode;
    m.overlay = pl->pic.overlay;
    m.exposure = R->T.k;
    m.exposure_auto = o->exposure_auto;
    m.layout = R->src->layout;
    m.filter = pl->pic.is_filter && pl->pic.filter_text[0] ? pl->pic.filter_text : NULL;
    m.raw = pl->pic.raw;
    m.look = &pl->pic.look;
    m.software = software;
    tool_r13_build(&m, &t);
    return tool_plot_begin(&pl->pic, R->src->width, R->src->height, o->legend, o->label, t.text, t.count, err,
                           err_size);
}

/* Pass 2: open every output, reduce once per band, shade every output, stream the PNG rows; each output
 * is finished (synced, still a temporary file) by its sink after the last band. */
static int render_pass(const cli_opts *o, cli_render *R)
{
    char err[512];
    size_t i;
    int st;
    for (i = 0; i < R->T.n_plots; i++) {
        st = plot_begin(o, R, &R->T.plots[i], err, sizeof err);
        if (st) {
            tool_error(R->T.plots[i].pic.path ? R->T.plots[i].pic.path : R->src->label, "%s", err);
            return st;
        }
    }
    st = tool_render_bands(&R->T, R->threads, err, sizeof err);
    if (st) {
        /* decode errors name the input, errors of a plot's sink (writing) that plot's output */
        const char *who = R->src->label;
        for (i = 0; i < R->T.n_plots; i++)
            if (R->T.plots[i].failed && R->T.plots[i].pic.path) {
                who = R->T.plots[i].pic.path;
                break;
            }
        tool_error(who, "%s", err);
        return st;
    }
    for (i = 0; i < R->T.n_plots; i++) { /* a no-op for those finished by their sinks: all but without bands */
        st = tool_plot_finish(&R->T.plots[i].pic, err, sizeof err);
        if (st) {
            tool_error(R->T.plots[i].pic.path ? R->T.plots[i].pic.path : R->src->label, "%s", err);
            return st;
        }
    }
    return 0;
}

/* ---- After the work: warnings, hints, --strict ------------------------------------------------------ */

static void print_hints(const cli_opts *o, const cli_render *R, const char *stem)
{
    const cli_source *src = R->src;
    uint64_t total = (uint64_t)src->width * src->height, weak = R->T.stats.dop.hist[0] + R->T.stats.dop.hist[1];
    int uses_grey = 0;
    size_t i;

    if (o->quiet)
        return;
    cli_source_notes(o, src);
    if (polvis_layout_warnings(src->layout) & POLVIS_WARN_S0_ONLY)
        tool_note(CLI_NOTE_S0_ONLY, src->label, "warning: %s",
                 "the layer has S0 only (no S1, S2, S3): every pixel reads as unpolarised");
    for (i = 0; i < R->T.n_plots; i++)
        if (R->T.plots[i].pic.overlay != POLVIS_OVERLAY_NONE)
            uses_grey = 1;
    if (!o->exposure_auto && uses_grey && R->T.stats.clipped * 100 > total) {
        char kbuf[40];
        tool_fmt_shortest(kbuf, sizeof kbuf, R->T.k);
        tool_note(CLI_NOTE_CLIPPED, src->label, "hint: %.1f%% of the pixels are clipped to white in the grey base "
                 "(k*Y > 1 at exposure %s); try --exposure auto", 100.0 * (double)R->T.stats.clipped / (double)total, kbuf);
    }
    /* Most of the polarisation is weak: more than half of the valid pixels (finite, S0 > 0) have
     * DOP < 0.2 (histogram bins 0 and 1). The overlays apply F twice and fade such pixels to nearly
     * grey (spec Clarification 15: R - G is 1, 3 and 13 codes at DOP .05, .1, .2 on g = .18). */
    if (R->polar_overlay && R->T.stats.dop.valid > 0 && weak * 2 > R->T.stats.dop.valid) {
        double pct = 100.0 * (double)weak / (double)R->T.stats.dop.valid;
        if (o->all || o->demo)
            tool_note(CLI_NOTE_WEAK, src->label, "hint: %.1f%% of the valid pixels have DOP < 0.2, which the "
                     "overlays fade to nearly grey (spec Clarification 15); the stand-alone plots (%s.MODE.none.png) "
                     "show it better", pct, stem);
        else
            tool_note(CLI_NOTE_WEAK, src->label, "hint: %.1f%% of the valid pixels have DOP < 0.2, which the "
                     "overlays fade to nearly grey (spec Clarification 15); the stand-alone plot (--overlay none) "
                     "shows it better", pct);
    }
}

static int strict_status(const cli_opts *o, const cli_render *R)
{
    uint64_t flagged = 0;
    unsigned c;
    if (!o->strict)
        return 0;
    for (c = 1; c < POLVIS_SANITY_CAUSE_COUNT; c++)
        flagged += R->T.stats.counts.count[c];
    flagged += R->T.stats.counts.dark; /* spec 24.3: --strict counts DARK as flagged */
    if (!flagged)
        return 0;
    if (!o->quiet)
        tool_error(R->src->label, "--strict: the sanity check flagged %llu pixel%s", (unsigned long long)flagged,
                   flagged == 1 ? "" : "s");
    return TOOL_EXIT_STRICT;
}

/* The outputs of one run: plan them, check them, the passes, keys and sheet, --stats, the hints. */
static int render_all(const cli_opts *o, cli_render *R, const char *dir, const char *stem)
{
    int st;

    st = plan_plots(o, R, dir, stem);
    if (st) {
        tool_error(R->src->label, "out of memory");
        return st;
    }
    st = cli_budget_check(o, R->src, R->T.plots, R->T.n_plots, dir && R->want[CLI_ALL_SHEET] ? CLI_BUDGET_SHEET : 0,
                          &R->threads);
    if (!st)
        cli_budget_apply(o, R->threads);
    if (!st && dir)
        st = cli_set_ensure_dir(&R->set, dir);
    if (!st && dir)
        st = cli_set_open(&R->set, dir, stem, R->want);
    if (st)
        return st;
    st = exposure_and_params(o, R);
    if (!st)
        st = render_pass(o, R);
    if (!st && dir)
        st = cli_set_write_keys(&R->set, &o->look, dir);
    if (!st && dir)
        st = cli_set_write_sheet(&R->set, o, R->T.plots, R->T.k, R->src->layout, dir, stem);
    if (!st)
        st = cli_set_publish(&R->set, R->T.plots, R->T.n_plots);
    if (st)
        return st;
    if (o->stats)
        cli_print_stats(stdout, R->src, R->T.k, o->exposure_auto, &R->T.stats, o->look.min_s0 > 0.0);
    print_hints(o, R, stem);
    return strict_status(o, R);
}

int cli_run_render(const cli_opts *o)
{
    cli_source src;
    cli_render R;
    char *stem = NULL;
    const char *dir = NULL;
    int st;

    memset(&R, 0, sizeof R);
    tool_render_init(&R.T);
    st = cli_source_open(o, &src);
    if (st) {
        cli_source_free(&src);
        return st;
    }
    R.o = o;
    R.src = &src;
    R.T.producer = &src.producer;
    R.T.layout = src.layout;
    R.T.count = src.count;
    R.T.k = o->exposure;
    R.T.min_s0 = o->look.min_s0;
    if (o->all || o->demo) {
        dir = o->output ? o->output : DEMO_DIR_DEFAULT;
        stem = o->demo ? malloc(5) : cli_input_stem(o->input);
        if (stem && o->demo)
            memcpy(stem, "demo", 5);
    }
    if (dir && !stem) {
        tool_error(src.label, "out of memory");
        st = TOOL_EXIT_INTERNAL;
    } else {
        st = render_all(o, &R, dir, stem);
    }
    tool_render_free(&R.T);
    cli_set_end(&R.set, dir, st, o->quiet);
    free(stem);
    cli_source_free(&src);
    return st;
}
