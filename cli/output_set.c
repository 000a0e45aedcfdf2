/* output_set.c - the output set of --all and --demo (output_set.h): the colour keys and the contact
 * sheet, and the all-or-none publication of every output of a run (render.c streams the plots).
 *
 * Order of a run, as render.c calls it (tool_files.c has checked that no output is an input): make the
 * directory, open the keys and the sheet (temporary files), [the plots are streamed], write the keys,
 * write the sheet, publish everything, end (remove what is left unpublished; on failure the directory
 * this run made).
 */
#include "output_set.h"

#include "tool_fmt.h"
#include "tool_keys.h"
#include "tool_png.h"
#include "tool_r13.h"
#include "tool_sheet.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* DIR/STEM.<mode>.key.png for m < CLI_KEY_COUNT, DIR/STEM.sheet.png for m == CLI_KEY_COUNT. */
static char *set_path(unsigned m, const char *dir, const char *stem)
{
    return cli_all_path(CLI_ALL_PLOT_COUNT + m, dir, stem);
}

int cli_set_ensure_dir(cli_output_set *set, const char *dir)
{
    struct stat st;
    set->dir_created = 0;
    if (stat(dir, &st) == 0) {
        if (!S_ISDIR(st.st_mode)) {
            tool_error(dir, "not a directory");
            return TOOL_EXIT_OUTPUT;
        }
        return 0;
    }
    if (mkdir(dir, 0777) == 0) {
        set->dir_created = 1;
        return 0;
    }
    if (errno != EEXIST) {
        int e = errno;
        tool_error(dir, "cannot create the output directory: %s", strerror(e));
        return TOOL_EXIT_OUTPUT;
    }
    return 0;
}

/* Opened before the first output is written, so that a blocked name (a directory, an unwritable
 * folder) stops the run before anything is written. */
int cli_set_open(cli_output_set *set, const char *dir, const char *stem, const unsigned char *want)
{
    char err[512];
    unsigned m;
    int st;
    for (m = 0; m <= CLI_KEY_COUNT; m++) {
        int is_sheet = m == CLI_KEY_COUNT;
        char *path;
        if (want && !want[CLI_ALL_PLOT_COUNT + m]) /* the keys, then the sheet (CLI_ALL_SHEET) */
            continue;
        path = set_path(m, dir, stem);
        if (!path) {
            tool_error(dir, "out of memory");
            return TOOL_EXIT_INTERNAL;
        }
        if (is_sheet)
            set->sheet_path = path;
        else
            set->key_path[m] = path;
        st = tool_output_open(is_sheet ? &set->sheet_out : &set->key_out[m], path, err, sizeof err);
        if (st) {
            tool_error(path, "%s", err);
            return st;
        }
    }
    return 0;
}

/* One whole image to an opened output, finished (not yet renamed). */
static int png_to_output(tool_output *out, const char *path, const uint8_t *rgb, uint32_t w, uint32_t h,
                         const tool_png_text *text, size_t n)
{
    char err[512];
    int st = tool_png_image(out->fp, rgb, w, h, text, n, err, sizeof err);
    if (!st)
        st = tool_output_finish(out, err, sizeof err);
    if (st)
        tool_error(path, "%s", err);
    return st;
}

/* The contact sheet to an opened output row by row (never whole in memory), finished. */
static int sheet_to_output(tool_output *out, const char *path, const tool_sheet *sheet, const tool_png_text *text,
                           size_t n)
{
    char err[512];
    int st = tool_sheet_png(sheet, out->fp, text, n, err, sizeof err);
    if (!st)
        st = tool_output_finish(out, err, sizeof err);
    if (st)
        tool_error(path, "%s", err);
    return st;
}

/* The text chunks of a key (kind != 0, with the looks its kind takes) or of the contact sheet (spec R13:
 * no rendering chunks). */
static void set_text(const char *content, uint32_t kind, const tool_look *look, char software[64], tool_r13_text *t)
{
    tool_r13 m;
    memset(&m, 0, sizeof m);
    snprintf(software, 64, PROG " %s", CLI_VERSION);
    m.content = content;
    m.kind = kind;
    m.look = look;
    m.software = software;
    tool_r13_build(&m, t);
}

int cli_set_write_keys(cli_output_set *set, const tool_look *look, const char *dir)
{
    char software[64];
    tool_r13_text text;
    unsigned m;
    int st;

    for (m = 0; m < CLI_KEY_COUNT; m++) {
        tool_rgb8 key;
        uint32_t mode = cli_key_mode(m);
        if (!set->key_path[m])
            continue;
        memset(&key, 0, sizeof key);
        if (tool_legend_look(mode, POLVIS_OVERLAY_NONE, look, TOOL_LEGEND_GREY, TOOL_KEY_HEIGHT, &key) != 0) {
            tool_error(dir, "out of memory (colour key)");
            return TOOL_EXIT_INTERNAL;
        }
        set_text("key", mode, look, software, &text);
        st = png_to_output(&set->key_out[m], set->key_path[m], key.pixels, key.width, key.height, text.text,
                           text.count);
        tool_rgb8_free(&key);
        if (st)
            return st;
    }
    return 0;
}

int cli_set_write_sheet(cli_output_set *set, const cli_opts *o, tool_render_plot *plots, double k,
                        const polvis_layout *layout, const char *dir, const char *stem)
{
    enum { SHEET_TILES = CLI_ALL_PLOT_COUNT };
    tool_tile *tiles[SHEET_TILES];
    const char *captions[SHEET_TILES];
    char capbuf[SHEET_TILES][48], title[320], kbuf[40], software[64], looks[96];
    tool_r13_text text;
    tool_sheet sheet;
    size_t i;
    int st;

    if (!set->sheet_path)
        return 0;
    /* rows: modes; columns: stand-alone (none), direct, luminance; then (spec 1.1) one row of the
     * intensity and the H and V polariser images, and the rows of s1, s2, s3; then (spec 1.2) the rows of
     * aolp, aolp-dolp and one of the intensity maps */
    for (i = 0; i < SHEET_TILES; i++) {
        tool_render_plot *pl = &plots[i];
        tiles[i] = pl->pic.tile.row ? &pl->pic.tile : NULL;
        if (pl->caption)
            snprintf(capbuf[i], sizeof capbuf[i], "%s", pl->caption);
        else
            snprintf(capbuf[i], sizeof capbuf[i], "%s%s - %s", tool_kind_of(pl->pic.mode)->name,
                     pl->pic.raw ? " raw" : "", tool_composition_name(pl->pic.overlay));
        captions[i] = capbuf[i];
    }
    tool_fmt_shortest(kbuf, sizeof kbuf, k); /* human-readable; the PNGs' metadata keeps %.17g */
    /* spec 1.2: the wheel of the aolp rows, and a palette or noise floor when given */
    snprintf(looks, sizeof looks, " - %s wheel%s%s", polvis_wheel_name(o->look.wheel),
             o->look.palette != POLVIS_PALETTE_STANDARD ? " - cb palette" : "", o->look.min_s0 > 0.0 ? " - min S0 " : "");
    if (o->look.min_s0 > 0.0)
        tool_fmt_shortest(looks + strlen(looks), sizeof looks - strlen(looks), o->look.min_s0);
    snprintf(title, sizeof title, "%s - polvis spec %s - exposure %s (%s) - %s%s", stem,
             polvis_spec_version_string(), kbuf, o->exposure_auto ? "auto" : "explicit",
             polvis_layout_reduction_text(layout), looks);
    if (tool_sheet_begin_tiles(&sheet, tiles, captions, TOOL_COMPOSITION_COUNT, SHEET_TILES / TOOL_COMPOSITION_COUNT,
                         title) != 0) {
        tool_error(dir, "out of memory (contact sheet)");
        return TOOL_EXIT_INTERNAL;
    }
    set_text("sheet", 0, NULL, software, &text);
    st = sheet_to_output(&set->sheet_out, set->sheet_path, &sheet, text.text, text.count);
    tool_sheet_end(&sheet);
    return st;
}

int cli_set_publish(cli_output_set *set, tool_render_plot *plots, size_t n_plots)
{
    char err[512];
    size_t i, plots_ok = 0, keys_ok = 0;
    int st = 0;
    for (i = 0; i < n_plots && !st; i++) {
        if (!plots[i].pic.path) /* a tile of the sheet only (--outputs) */
            continue;
        st = tool_plot_publish(&plots[i].pic, err, sizeof err);
        if (st)
            tool_error(plots[i].pic.path, "%s", err);
        else
            plots_ok = i + 1;
    }
    for (i = 0; i < CLI_KEY_COUNT && !st; i++) {
        if (!set->key_path[i])
            continue;
        st = tool_output_publish(&set->key_out[i], err, sizeof err);
        if (st)
            tool_error(set->key_path[i], "%s", err);
        else
            keys_ok = i + 1;
    }
    if (!st && set->sheet_path) {
        st = tool_output_publish(&set->sheet_out, err, sizeof err);
        if (st)
            tool_error(set->sheet_path, "%s", err);
    }
    if (st) { /* undo the renames of this run */
        for (i = 0; i < plots_ok; i++)
            if (plots[i].pic.path)
                unlink(plots[i].pic.path);
        for (i = 0; i < keys_ok; i++)
            if (set->key_path[i])
                unlink(set->key_path[i]);
    }
    return st;
}

void cli_set_end(cli_output_set *set, const char *dir, int st, int quiet)
{
    size_t i;
    for (i = 0; i < CLI_KEY_COUNT; i++) {
        tool_output_abort(&set->key_out[i]); /* no-op when published or never opened */
        free(set->key_path[i]);
    }
    tool_output_abort(&set->sheet_out);
    free(set->sheet_path);
    if (st && st != TOOL_EXIT_STRICT && set->dir_created && rmdir(dir) != 0 && !quiet)
        tool_error(dir, "warning: the output directory this run created could not be removed: %s", strerror(errno));
}
