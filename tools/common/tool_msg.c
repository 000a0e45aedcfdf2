/* tool_msg.c - the one-line messages of the polvis tools (see tool_msg.h). */
#include "tool_msg.h"

#include <stdio.h>

static const char *g_program = "polvis-c";

void tool_set_program(const char *name)
{
    if (name && *name)
        g_program = name;
}

const char *tool_program(void)
{
    return g_program;
}

/* The line is formatted first and written with one fwrite: stderr is unbuffered, so piecewise
 * fprintf calls became several write()s, and the lines of frame workers running at the same time
 * (frames.c) could interleave mid-line. One write of at most PIPE_BUF (4096) bytes reaches a pipe
 * whole; a longer line (rare: a very long path) is written in pieces, as before. */
void tool_verror(const char *file, const char *fmt, va_list ap)
{
    char line[4096];
    size_t used;
    int n;
    va_list again;

    va_copy(again, ap);
    if (file)
        n = snprintf(line, sizeof line, "%s: %s: ", g_program, file);
    else
        n = snprintf(line, sizeof line, "%s: ", g_program);
    used = n > 0 ? (size_t)n : 0;
    n = used < sizeof line ? vsnprintf(line + used, sizeof line - used, fmt, again) : -1;
    va_end(again);
    if (n >= 0 && used + (size_t)n + 1 < sizeof line) {
        used += (size_t)n;
        line[used++] = '\n';
        fwrite(line, 1, used, stderr);
        return;
    }
    if (file)
        fprintf(stderr, "%s: %s: ", g_program, file);
    else
        fprintf(stderr, "%s: ", g_program);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

void tool_error(const char *file, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tool_verror(file, fmt, ap);
    va_end(ap);
}

void tool_set_err(char *err, size_t err_size, const char *fmt, ...)
{
    va_list ap;
    if (err == NULL || err_size == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, err_size, fmt, ap);
    va_end(ap);
}
