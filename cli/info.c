/* info.c - polvis-c --info: the parts, channels and attributes of an OpenEXR file and the Stokes layout
 * that libpolvis detects in each part (text on stdout). Every text that comes from the file or the command
 * line (the file name, part, layer and channel names, the handedness attribute, the layout's problem) is
 * escaped as the messages are (tool_msg.h), so that a hostile file cannot write control bytes to a
 * terminal. */
#include "cli.h"

#include "tool_exr.h"
#include "source.h"
#include "tool_stdout.h"

#include <stdio.h>

/* pre, then s escaped (tool_fputs_escaped), then post: a write error shows in tool_stdout_flush. */
static void info_text(const char *pre, const char *s, const char *post)
{
    fputs(pre, stdout);
    (void)tool_fputs_escaped(s, stdout);
    fputs(post, stdout);
}

static void info_window(const char *what, const int32_t *w)
{
    printf("  %s: (%d %d)-(%d %d), %lldx%lld\n", what, (int)w[0], (int)w[1], (int)w[2], (int)w[3],
           (long long)w[2] - w[0] + 1, (long long)w[3] - w[1] + 1);
}

/* The detected Stokes layout of a part. */
static void info_layout(const cli_opts *o, const tool_exr_part_info *p, const polvis_layout *L)
{
    uint32_t k, comps = polvis_layout_components(L), nch = polvis_layout_channel_count(L);
    const char *layer = polvis_layout_layer(L);
    if (*layer)
        info_text("  stokes layer: \"", layer, "\"\n");
    else
        printf("  stokes layer: (root)\n");
    printf("  stokes layout: %s\n", polvis_layout_kind_name(polvis_layout_kind(L)));
    printf("  components:");
    for (k = 0; k < 4; k++)
        if (comps & (1u << k))
            printf(" S%u", (unsigned)k);
    printf("\n  channel set (%u):", (unsigned)nch);
    for (k = 0; k < nch; k++)
        info_text(" ", polvis_layout_channel_suffix(L, k), "");
    printf("\n  reduction: %s\n", polvis_layout_reduction_text(L));
    printf("  handedness: %s (%s)\n", polvis_layout_handedness(L) < 0 ? "left" : "right",
           o->handedness ? "--handedness" : (p->handedness ? "attribute" : "attribute absent"));
    if (polvis_layout_warnings(L) & POLVIS_WARN_S0_ONLY)
        printf("  warnings: S0 only (no S1, S2, S3): every pixel reads as unpolarised\n");
    else
        printf("  warnings: none\n");
    for (k = 0; k < nch; k++) {
        uint32_t q;
        for (q = 0; q < 4; q++) {
            int32_t idx = polvis_layout_input_index(L, q, k);
            if (idx >= 0 && (p->channels[idx].x_sampling != 1 || p->channels[idx].y_sampling != 1))
                info_text("  warning: ", p->channels[idx].name, " is subsampled; polvis-c cannot render this part\n");
        }
    }
    if (p->storage == TOOL_EXR_DEEP_SCANLINE || p->storage == TOOL_EXR_DEEP_TILED)
        printf("  warning: deep data; polvis-c cannot render this part\n");
}

int cli_run_info(const cli_opts *o)
{
    tool_exr_file *f = NULL;
    char err[512], detail[512], problem[1024];
    int st, n, i, sel = 0;
    size_t c;

    st = tool_exr_open(o->input, &f, err, sizeof err);
    if (st) {
        tool_error(o->input, "%s", err);
        return st;
    }
    st = cli_select_part(o, f, o->input, &sel);
    if (st) {
        tool_exr_close(f);
        return st;
    }
    n = tool_exr_part_count(f);
    info_text("file: ", o->input, "\n");
    printf("parts: %d\n", n);
    for (i = 0; i < n; i++) {
        const tool_exr_part_info *p = tool_exr_get_part(f, i);
        polvis_layout_params lp;
        polvis_layout *L = NULL;
        polvis_result r;
        printf("part %d: ", i);
        if (p->name)
            info_text("\"", p->name, "\"");
        else
            fputs("(unnamed)", stdout);
        printf("%s\n", i == sel ? " (selected)" : "");
        printf("  type: %s\n", tool_exr_storage_name(p->storage));
        info_window("data window", p->data_window);
        info_window("display window", p->display_window);
        printf("  compression: %s\n", tool_exr_compression_name(p->compression));
        printf("  line order: %s\n", tool_exr_line_order_name(p->line_order));
        if (p->storage == TOOL_EXR_TILED || p->storage == TOOL_EXR_DEEP_TILED)
            printf("  tiles: %ux%u, %s\n", (unsigned)p->tile_w, (unsigned)p->tile_h,
                   tool_exr_level_mode_name(p->tile_level_mode));
        printf("  channels: %u\n", (unsigned)p->channel_count);
        for (c = 0; c < p->channel_count; c++) {
            info_text("    ", p->channels[c].name, ": ");
            printf("%s, sampling %d %d\n", tool_exr_pixel_type_name(p->channels[c].pixel_type),
                   (int)p->channels[c].x_sampling, (int)p->channels[c].y_sampling);
        }
        if (p->handedness)
            info_text("  polarisationHandedness: \"", p->handedness, "\"\n");
        else if (p->handedness_bad_type)
            printf("  polarisationHandedness: (not a string)\n");
        if (p->has_chromaticities)
            printf("  chromaticities: red %.9g %.9g, green %.9g %.9g, blue %.9g %.9g, white %.9g %.9g\n",
                   (double)p->chromaticities[0], (double)p->chromaticities[1], (double)p->chromaticities[2],
                   (double)p->chromaticities[3], (double)p->chromaticities[4], (double)p->chromaticities[5],
                   (double)p->chromaticities[6], (double)p->chromaticities[7]);
        cli_layout_params_from_opts(o, &lp);
        lp.handedness = o->handedness ? o->handedness : p->handedness;
        if (p->has_chromaticities)
            lp.chromaticities = p->chromaticities;
        if (p->channel_count == 0) {
            cli_layout_problem(problem, sizeof problem, POLVIS_ERR_NO_STOKES, NULL, NULL, 0);
            info_text("  stokes: none (", problem, ")\n");
            continue;
        }
        r = polvis_layout_create(&lp, p->channel_names, p->channel_count, &L, detail, sizeof detail);
        if (r != POLVIS_OK) {
            cli_layout_problem(problem, sizeof problem, r, detail, p->channel_names, p->channel_count);
            info_text(r == POLVIS_ERR_NO_STOKES ? "  stokes: none (" : "  stokes: error (", problem, ")\n");
            continue;
        }
        info_layout(o, p, L);
        polvis_layout_destroy(L);
    }
    tool_stdout_flush();
    tool_exr_close(f);
    return 0;
}
