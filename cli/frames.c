/* frames.c - many inputs in one run of polvis-c (see cli.h): `polvis-c --mode dop a.exr b.exr -o
 * 'out/{stem}.{mode}.{overlay}.png'`, `polvis-c --all @frames.txt -o out/`.
 *
 * Each frame runs in a child process (fork) doing exactly what a run with that one input would do, so
 * a frame that fails (or crashes) cannot disturb the others: its one-line error names its file, the
 * others finish, and the exit status is the largest of the frames' statuses. -j N runs up to N frames
 * at a time (each with N / running threads, at least 1). A progress line is drawn on stderr when stderr
 * is a terminal (and not -q). Nothing here distributes work to other machines: see polvis-c(1) for GNU
 * parallel and a SLURM array job.
 */
#include "cli.h"

#include "camera.h"
#include "cli_png.h"
#include "outputs.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define FRAME_MAX_RUNNING 1024

static volatile sig_atomic_t g_stop;
static pid_t g_children[FRAME_MAX_RUNNING];

static void on_frame_signal(int sig)
{
    int i;
    g_stop = sig;
    for (i = 0; i < FRAME_MAX_RUNNING; i++)
        if (g_children[i] > 0)
            kill(g_children[i], sig);
}

int cli_frames_wanted(const cli_opts *o)
{
    if (cli_camera_input(o))
        return 0; /* several inputs are the exposures of one camera frame (camera.c) */
    return o->input_count > 1 || (o->input && o->input[0] == '@') ||
           (o->output && strpbrk(o->output, "{}") != NULL);
}

/* The tokens of an output pattern: {stem}, {mode}, {overlay}. Returns the expanded string (malloc'd),
 * or NULL with a cause in err. mode/overlay NULL: those tokens are not allowed. */
static char *cli_expand_pattern(const char *pat, const char *stem, const char *mode, const char *overlay, char *err,
                         size_t err_size)
{
    size_t cap = strlen(pat) + 1, n = 0;
    const char *p;
    char *out;
    for (p = pat; *p; p++)
        if (*p == '{')
            cap += strlen(stem) + (mode ? strlen(mode) : 0) + (overlay ? strlen(overlay) : 0);
    out = malloc(cap);
    if (!out) {
        snprintf(err, err_size, "out of memory");
        return NULL;
    }
    for (p = pat; *p;) {
        const char *v = NULL;
        size_t len = 0;
        if (*p == '}') {
            snprintf(err, err_size, "'}' without '{' (tokens: {stem}, {mode}, {overlay})");
            free(out);
            return NULL;
        }
        if (*p != '{') {
            out[n++] = *p++;
            continue;
        }
        if (strncmp(p, "{stem}", 6) == 0)
            v = stem, len = 6;
        else if (strncmp(p, "{mode}", 6) == 0)
            v = mode, len = 6;
        else if (strncmp(p, "{overlay}", 9) == 0)
            v = overlay, len = 9;
        if (!len) {
            const char *e = strchr(p, '}');
            snprintf(err, err_size, "unknown token '%.*s' (tokens: {stem}, {mode}, {overlay})",
                     e ? (int)(e - p + 1) : (int)strlen(p), p);
            free(out);
            return NULL;
        }
        if (!v) {
            snprintf(err, err_size, "%.*s applies to --mode only (--all names its files DIR/STEM.MODE.OVERLAY.png)",
                     (int)len, p);
            free(out);
            return NULL;
        }
        memcpy(out + n, v, strlen(v));
        n += strlen(v);
        p += len;
    }
    out[n] = '\0';
    return out;
}

/* Appends the lines of @LIST (one path a line; empty lines skipped; no other syntax). */
static int read_list(const char *list, const char ***v, size_t *n, size_t *cap)
{
    FILE *fp = fopen(list, "r");
    char *line = NULL;
    size_t lcap = 0;
    ssize_t len;
    if (!fp) {
        tool_error(list, "cannot read the list of inputs: %s", strerror(errno));
        return TOOL_EXIT_INPUT;
    }
    while ((len = getline(&line, &lcap, fp)) >= 0) {
        char *s;
        while (len > 0 && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            line[--len] = '\0';
        if (len == 0)
            continue;
        if (*n == *cap) {
            const char **nv;
            *cap = *cap ? *cap * 2 : 64;
            nv = realloc((void *)*v, *cap * sizeof **v);
            if (!nv)
                goto oom;
            *v = nv;
        }
        s = malloc((size_t)len + 1);
        if (!s)
            goto oom;
        memcpy(s, line, (size_t)len + 1);
        (*v)[(*n)++] = s;
    }
    if (ferror(fp)) {
        tool_error(list, "cannot read the list of inputs: %s", strerror(errno));
        free(line);
        fclose(fp);
        return TOOL_EXIT_INPUT;
    }
    free(line);
    fclose(fp);
    return 0;
oom:
    free(line);
    fclose(fp);
    tool_error(NULL, "out of memory");
    return TOOL_EXIT_INTERNAL;
}

typedef struct frame {
    const char *input;
    char *output;  /* expanded -o (NULL: none given) */
    char *stem;
    int status;    /* -1: not run yet */
} frame;

static const char *mode_token(const cli_opts *o)
{
    const char *n = cli_extra_mode_name(o->mode);
    return n ? n : "mode";
}

static void progress(size_t done, size_t total, size_t failed, int final)
{
    fprintf(stderr, "\r" PROG ": %zu/%zu frames done, %zu failed%s", done, total, failed, final ? "\n" : "");
    fflush(stderr);
}

static int run_one(const cli_opts *o, const frame *f, unsigned threads)
{
    cli_opts c = *o;
    const char *one[1];
    one[0] = f->input;
    c.input = f->input;
    c.inputs = one;
    c.input_count = 1;
    c.output = f->output;
    c.threads = threads;
    cli_png_set_threads(threads);
    return cli_run_action(&c);
}

static int build_frames(const cli_opts *o, frame **out, size_t *count)
{
    const char **names = NULL;
    size_t n = 0, cap = 0, i, j;
    frame *fr;
    int st = 0;
    char err[256];

    for (i = 0; i < o->input_count; i++) {
        const char *a = o->inputs[i];
        if (a[0] == '@') {
            st = read_list(a + 1, &names, &n, &cap);
            if (st)
                break;
            continue;
        }
        if (n == cap) {
            const char **nv;
            cap = cap ? cap * 2 : 64;
            nv = realloc((void *)names, cap * sizeof *names);
            if (!nv) {
                tool_error(NULL, "out of memory");
                st = TOOL_EXIT_INTERNAL;
                break;
            }
            names = nv;
        }
        names[n++] = a; /* not ours: marked by pointing into argv (freed below by comparison) */
    }
    fr = st ? NULL : calloc(n ? n : 1, sizeof *fr);
    if (!st && !fr) {
        tool_error(NULL, "out of memory");
        st = TOOL_EXIT_INTERNAL;
    }
    if (!st && n == 0)
        st = cli_usage_error("the list of inputs is empty");
    for (i = 0; !st && i < n; i++) {
        fr[i].input = names[i];
        fr[i].status = -1;
        fr[i].stem = cli_input_stem(names[i]);
        if (!fr[i].stem) {
            tool_error(NULL, "out of memory");
            st = TOOL_EXIT_INTERNAL;
            break;
        }
        if (o->output && o->have_mode) {
            const char *ov = polvis_overlay_name((polvis_overlay)o->overlay);
            fr[i].output = cli_expand_pattern(o->output, fr[i].stem, mode_token(o), ov ? ov : "none", err, sizeof err);
        } else if (o->output) {
            fr[i].output = cli_expand_pattern(o->output, fr[i].stem, NULL, NULL, err, sizeof err);
        }
        if (o->output && !fr[i].output)
            st = cli_usage_error("-o '%s': %s", o->output, err);
    }
    /* two frames must not write the same file */
    for (i = 0; !st && i < n; i++)
        for (j = i + 1; !st && j < n; j++) {
            int same;
            if (o->have_mode)
                same = fr[i].output && fr[j].output && strcmp(fr[i].output, fr[j].output) == 0;
            else
                same = strcmp(fr[i].stem, fr[j].stem) == 0 &&
                       (!fr[i].output || strcmp(fr[i].output, fr[j].output) == 0);
            if (same)
                st = cli_usage_error("'%s' and '%s' would write the same output%s", fr[i].input, fr[j].input,
                                     o->have_mode ? " (put {stem} in -o)" : "s (the same stem)");
        }
    /* free the names read from lists (those not in argv) */
    *out = fr;
    *count = n;
    free((void *)names);
    if (st && fr) {
        for (i = 0; i < n; i++) {
            free(fr[i].output);
            free(fr[i].stem);
        }
        free(fr);
        *out = NULL;
    }
    return st;
}

static int is_argv_name(const cli_opts *o, const char *s)
{
    size_t i;
    for (i = 0; i < o->input_count; i++)
        if (o->inputs[i] == s)
            return 1;
    return 0;
}

int cli_run_frames(const cli_opts *o)
{
    frame *fr = NULL;
    size_t n = 0, next = 0, done = 0, failed = 0, i;
    unsigned running = 0, max_run, per;
    int st, worst = 0, tty = !o->quiet && isatty(2);
    pid_t pids[FRAME_MAX_RUNNING];
    size_t idx[FRAME_MAX_RUNNING];

    if (o->stats || o->info || o->maps || o->demo || o->demo_exr)
        return cli_usage_error("several inputs (or @LIST, or an -o pattern) go with --mode and --all only");
    if (o->have_mode && o->output && strcmp(o->output, "-") == 0)
        return cli_usage_error("several inputs cannot all be written to stdout (-o -)");
    st = build_frames(o, &fr, &n);
    if (st)
        return st;
    if (n == 1) { /* one frame: no child process */
        st = run_one(o, &fr[0], o->threads);
        goto out;
    }
    max_run = o->threads < n ? o->threads : (unsigned)n;
    if (max_run > FRAME_MAX_RUNNING)
        max_run = FRAME_MAX_RUNNING;
    if (max_run < 1)
        max_run = 1;
    per = o->threads / max_run ? o->threads / max_run : 1;
    cli_catch_stop_signals(on_frame_signal);
    fflush(stdout);
    fflush(stderr);
    if (tty)
        progress(0, n, 0, 0);
    while (done < n) {
        while (!g_stop && running < max_run && next < n) {
            pid_t pid = fork();
            if (pid < 0) {
                if (running > 0)
                    break; /* try again when one ends */
                tool_error(fr[next].input, "cannot start a process: %s", strerror(errno));
                fr[next].status = TOOL_EXIT_INTERNAL;
                failed++;
                done++;
                next++;
                continue;
            }
            if (pid == 0) {
                memset(g_children, 0, sizeof g_children);
                cli_catch_stop_signals(cli_signal_abort_outputs); /* what main() installs */
                _exit(run_one(o, &fr[next], per) & 0xff);
            }
            for (i = 0; i < FRAME_MAX_RUNNING && g_children[i] > 0; i++)
                ;
            g_children[i] = pid;
            pids[i] = pid;
            idx[i] = next;
            running++;
            next++;
        }
        if (running == 0) {
            if (g_stop)
                break;
            continue;
        }
        {
            int ws;
            pid_t pid = waitpid(-1, &ws, 0);
            if (pid < 0) {
                if (errno == EINTR)
                    continue;
                break;
            }
            for (i = 0; i < FRAME_MAX_RUNNING; i++)
                if (g_children[i] == pid)
                    break;
            if (i == FRAME_MAX_RUNNING)
                continue;
            g_children[i] = 0;
            running--;
            done++;
            if (WIFEXITED(ws)) {
                fr[idx[i]].status = WEXITSTATUS(ws);
            } else {
                fr[idx[i]].status = TOOL_EXIT_INTERNAL;
                if (tty)
                    fputc('\n', stderr);
                tool_error(fr[idx[i]].input, "the frame's process ended by signal %d",
                           WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
            }
            (void)pids;
            if (fr[idx[i]].status) {
                failed++;
                if (fr[idx[i]].status > worst)
                    worst = fr[idx[i]].status;
            }
            if (tty)
                progress(done, n, failed, done == n);
        }
    }
    if (g_stop) {
        if (tty)
            fputc('\n', stderr);
        signal(g_stop, SIG_DFL);
        raise(g_stop);
    }
    if (failed)
        tool_error(NULL, "%zu of %zu frames failed", failed, n);
    st = worst;
out:
    for (i = 0; i < n; i++) {
        if (!is_argv_name(o, fr[i].input))
            free((void *)fr[i].input);
        free(fr[i].output);
        free(fr[i].stem);
    }
    free(fr);
    return st;
}
