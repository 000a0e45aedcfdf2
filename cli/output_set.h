/* output_set.h - the output set of --all and --demo: the colour keys and the contact sheet beside the
 * plots, and the all-or-none rule for the whole set. Internal to cli/.
 *
 * Why a file of its own: render.c streams the plots; what makes the set of files appear together (or
 * not at all) is one rule, kept here: every key and the sheet are opened as temporary files before the
 * first output is written (a blocked name stops the run with nothing written), and the plots, keys
 * and sheet are renamed into place only when every one is written. */
#ifndef OUTPUT_SET_H
#define OUTPUT_SET_H
#include <stddef.h>

#include "cli.h"
#include "outputs.h"
#include "tool_output.h"
#include "tool_render.h"

typedef struct cli_output_set {
    tool_output key_out[CLI_KEY_COUNT];
    char *key_path[CLI_KEY_COUNT]; /* NULL: that key is not written (--mode, or --outputs without it) */
    tool_output sheet_out;
    char *sheet_path; /* NULL: no sheet */
    int dir_created;  /* the output directory was made by this run: removed again on failure */
} cli_output_set;

/* dir exists as a folder, or is made (set->dir_created). 0 or TOOL_EXIT_OUTPUT after the message. */
int cli_set_ensure_dir(cli_output_set *set, const char *dir);
/* Opens the key files and the sheet (temporary files): every one, or those want names (want[i] for file
 * i of --all, outputs.h: the keys from CLI_ALL_PLOT_COUNT, the sheet at CLI_ALL_SHEET). 0 or an exit
 * status after the message. */
int cli_set_open(cli_output_set *set, const char *dir, const char *stem, const unsigned char *want);
/* The colour keys opened, with the plots' look (spec 1.2: wheel, palette, floor), written and finished
 * (not yet renamed). */
int cli_set_write_keys(cli_output_set *set, const tool_look *look, const char *dir);
/* The contact sheet (when opened) of the CLI_ALL_PLOT_COUNT plots (their tiles), titled with the stem,
 * exposure k (auto or explicit), the reduction of layout and the looks given, written row by row;
 * finished, not yet renamed. */
int cli_set_write_sheet(cli_output_set *set, const cli_opts *o, tool_render_plot *plots, double k,
                        const polvis_layout *layout, const char *dir, const char *stem);
/* All written: renames the plots (those with a file), then the keys and the sheet opened, into place.
 * Should a rename fail, those this run already renamed are removed again (a file they replaced is not
 * restored). */
int cli_set_publish(cli_output_set *set, tool_render_plot *plots, size_t n_plots);
/* Removes the unpublished temporary files; after a failure (st not 0 nor TOOL_EXIT_STRICT) also the
 * directory this run created. Frees the paths. */
void cli_set_end(cli_output_set *set, const char *dir, int st, int quiet);

#endif
