/* tool_msg.c - the one-line messages of the polvis tools (see tool_msg.h). */
#include "tool_msg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *g_program = "polvis-c";
static int g_clear_line;

void tool_set_program(const char *name)
{
    if (name && *name)
        g_program = name;
}

const char *tool_program(void)
{
    return g_program;
}

void tool_msg_clear_line(int on)
{
    g_clear_line = on;
}

char *tool_vformat(const char *fmt, va_list ap)
{
    va_list again;
    char *s;
    int n;
    va_copy(again, ap);
    n = vsnprintf(NULL, 0, fmt, again);
    va_end(again);
    if (n < 0 || !(s = malloc((size_t)n + 1)))
        return NULL;
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    return s;
}

/* The length of the UTF-8 sequence at s (n bytes left) when it is valid and not a C1 control
 * (U+0080..U+009F, which terminals take as commands), else 0. */
static size_t utf8_printable(const unsigned char *s, size_t n)
{
    unsigned long cp;
    size_t len, i;
    if (s[0] >= 0xC2 && s[0] <= 0xDF)
        len = 2, cp = s[0] & 0x1Fu;
    else if (s[0] >= 0xE0 && s[0] <= 0xEF)
        len = 3, cp = s[0] & 0x0Fu;
    else if (s[0] >= 0xF0 && s[0] <= 0xF4)
        len = 4, cp = s[0] & 0x07u;
    else
        return 0;
    if (n < len)
        return 0;
    for (i = 1; i < len; i++) {
        if ((s[i] & 0xC0) != 0x80)
            return 0;
        cp = (cp << 6) | (s[i] & 0x3Fu);
    }
    if ((len == 3 && cp < 0x800) || (len == 4 && (cp < 0x10000 || cp > 0x10FFFF)) ||
        (cp >= 0xD800 && cp <= 0xDFFF) || cp <= 0x9F)
        return 0;
    return len;
}

/* The escaped form of the byte (or valid UTF-8 sequence) at s, n > 0 bytes left, into piece: a control
 * byte (0x00-0x1F, 0x7F), a byte that is not part of valid UTF-8 and a C1 control as \xHH, a backslash
 * as \\, anything else as itself. Returns its length; *adv receives the bytes of s it stands for. */
static size_t escape_piece(const unsigned char *s, size_t n, char piece[8], size_t *adv)
{
    const size_t u = s[0] >= 0x80 ? utf8_printable(s, n) : 0;
    *adv = 1;
    if (s[0] == '\\') {
        memcpy(piece, "\\\\", 2);
        return 2;
    }
    if (s[0] >= 0x20 && s[0] < 0x7F) {
        piece[0] = (char)s[0];
        return 1;
    }
    if (u > 0) {
        memcpy(piece, s, u);
        *adv = u;
        return u;
    }
    snprintf(piece, 8, "\\x%02x", s[0]);
    return 4;
}

/* Writes the bytes of text to buf (flushed to stderr when full), escaped (escape_piece). */
static void put_escaped(char *buf, size_t size, size_t *used, const char *text)
{
    const unsigned char *s = (const unsigned char *)text;
    size_t n = strlen(text), i = 0;
    while (i < n) {
        char piece[8];
        size_t adv, len = escape_piece(s + i, n - i, piece, &adv);
        if (*used + len > size) {
            fwrite(buf, 1, *used, stderr);
            *used = 0;
        }
        memcpy(buf + *used, piece, len);
        *used += len;
        i += adv;
    }
}

int tool_fputs_escaped(const char *text, FILE *fp)
{
    const unsigned char *s = (const unsigned char *)text;
    size_t n = strlen(text), i = 0;
    while (i < n) {
        char piece[8];
        size_t adv, len = escape_piece(s + i, n - i, piece, &adv);
        if (fwrite(piece, 1, len, fp) != len)
            return EOF;
        i += adv;
    }
    return 0;
}

/* The line is formatted first and written with one fwrite: stderr is unbuffered, so piecewise
 * fprintf calls became several write()s, and the lines of frame workers running at the same time
 * (frames.c) could interleave mid-line. One write of at most PIPE_BUF (4096) bytes reaches a pipe
 * whole; a longer line (rare: a very long path) is written in pieces. */
void tool_verror(const char *file, const char *fmt, va_list ap)
{
    char line[4096];
    size_t used = 0;
    char *text = tool_vformat(fmt, ap);
    if (g_clear_line) { /* the progress line of frames.c is erased first (a terminal) */
        memcpy(line, "\r\033[K", 4);
        used = 4;
    }
    put_escaped(line, sizeof line - 1, &used, g_program);
    put_escaped(line, sizeof line - 1, &used, ": ");
    if (file) {
        put_escaped(line, sizeof line - 1, &used, file);
        put_escaped(line, sizeof line - 1, &used, ": ");
    }
    put_escaped(line, sizeof line - 1, &used, text ? text : "(out of memory for the message)");
    line[used++] = '\n';
    fwrite(line, 1, used, stderr);
    free(text);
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
