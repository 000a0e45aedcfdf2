/* main.c - polvis-c, the reference command-line tool of polvis: Stokes OpenEXR in, the five
 * standardised polarisation plots (spec R10-R13) out as 8-bit sRGB PNGs.
 *
 * main() parses the command line (options.c), installs the signal handlers that remove unfinished
 * outputs, and runs one action: --info (info.c), --demo-exr (demo_exr.c), or the renders of --mode,
 * --all, --demo and --stats (render.c). cli.h lists the files.
 *
 * Exit statuses (tool_status.h): 0 ok, 1 usage, 2 input, 3 --strict and flagged pixels, 4 output,
 * 5 internal/memory.
 */
#include "cli.h"

#include "camera.h"

#include "cli_exr.h"
#include "cli_png.h"
#include "tool_output.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void print_version(void)
{
    char exr[64], png[64];
    cli_exr_version(exr, sizeof exr);
    cli_png_version(png, sizeof png);
    printf(PROG " %s\n", CLI_VERSION);
    printf("libpolvis %s\n", polvis_version_string());
    printf("polvis spec %s\n", polvis_spec_version_string());
    printf("%s\n", exr);
    printf("%s\n", png);
}

/* Every action ends here: what is still buffered for standard output (--stats, --info, --version,
 * --help) is flushed and checked, so that a full device or a closed pipe (SIGPIPE is ignored: EPIPE)
 * is output error 4 with a message rather than a lost output and status 0. */
static char stdout_buf[1u << 16];
static int stdout_errno; /* the errno of the first failed flush */

int cli_stdout_flush(void)
{
    errno = 0;
    if (fflush(stdout) != 0) {
        if (!stdout_errno)
            stdout_errno = errno;
        return -1;
    }
    return ferror(stdout) ? -1 : 0;
}

static int finish_stdout(int st)
{
    int bad, e;
    bad = cli_stdout_flush() != 0;
    e = stdout_errno;
    if (!bad || (st != 0 && st != TOOL_EXIT_STRICT)) /* an error already reported: one line only */
        return st;
    if (e)
        tool_error("standard output", "write error: %s", strerror(e));
    else
        tool_error("standard output", "write error (the output is incomplete)");
    return TOOL_EXIT_OUTPUT;
}

void cli_signal_abort_outputs(int sig)
{
    tool_output_abort_all_signal_safe();
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_catch_stop_signals(void (*handler)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
}

int main(int argc, char **argv)
{
    cli_opts o;
    int st;

    /* a closed pipe and a file-size limit become EPIPE and EFBIG, reported and cleaned up like any
     * other write error, instead of killing the program with a temporary file left behind */
    signal(SIGPIPE, SIG_IGN);
#ifdef SIGXFSZ
    signal(SIGXFSZ, SIG_IGN);
#endif
    /* one buffer for the whole text of --info, --stats, --help in most cases, so that the write that
     * fails is the one finish_stdout makes and its errno is in the message */
    if (!isatty(STDOUT_FILENO))
        setvbuf(stdout, stdout_buf, _IOFBF, sizeof stdout_buf);
    st = cli_parse_args(argc, argv, &o);
    if (st) {
        free((void *)o.inputs);
        return finish_stdout(st);
    }
    if (o.help) {
        free((void *)o.inputs);
        cli_print_help(stdout);
        return finish_stdout(0);
    }
    if (o.version) {
        free((void *)o.inputs);
        print_version();
        return finish_stdout(0);
    }
    tool_output_setup();
    cli_png_set_threads(o.threads);
    cli_png_set_level(o.png_level);
    cli_catch_stop_signals(cli_signal_abort_outputs);
    if (cli_frames_wanted(&o))
        st = cli_run_frames(&o);
    else
        st = cli_run_action(&o);
    free((void *)o.inputs);
    return finish_stdout(st);
}

int cli_run_action(const cli_opts *o)
{
    if (o->info)
        return cli_run_info(o);
    if (o->demo_exr)
        return cli_run_demo_exr(o);
    if (o->write_stokes) {
        int ws = cli_run_write_stokes(o);
        if (ws || (!o->have_mode && !o->all && !o->stats && !o->maps))
            return ws;
    }
    if (o->maps)
        return cli_run_maps(o);
    if (o->per_channel || o->mode == CLI_MODE_GLYPHS || o->mode == CLI_MODE_DOP_SPREAD ||
        o->mode == CLI_MODE_AOLP_SPREAD)
        return cli_run_glyphs(o);
    return cli_run_render(o);
}

