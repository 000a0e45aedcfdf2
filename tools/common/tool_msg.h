/* tool_msg.h - the one-line messages of the polvis tools on stderr.
 *
 * Every message is one line "PROGRAM: FILE: cause" (or "PROGRAM: cause" when no file is concerned),
 * PROGRAM being the name set by tool_set_program ("polvis-c" until then). The line is escaped so that it
 * stays one line of text whatever a name holds: a control byte (0x00-0x1F, 0x7F), a byte that is not
 * part of valid UTF-8, and a C1 control (U+0080-U+009F) are written as \xhh, a backslash as \\. */
#ifndef TOOL_MSG_H
#define TOOL_MSG_H
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#if defined(__GNUC__) || defined(__clang__)
#define TOOL_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define TOOL_PRINTF(f, a)
#endif

/* Sets the program name of every message (a string that outlives the calls, e.g. a literal). */
void tool_set_program(const char *name);
const char *tool_program(void);

/* "PROGRAM: FILE: <fmt ...>\n" on stderr; file NULL: "PROGRAM: <fmt ...>\n". */
void tool_error(const char *file, const char *fmt, ...) TOOL_PRINTF(2, 3);
void tool_verror(const char *file, const char *fmt, va_list ap);

/* On (a progress line is drawn on the terminal): every message first erases the line ("\r\033[K"). */
void tool_msg_clear_line(int on);

/* text on fp, escaped as the messages are: the names a file holds, printed on standard output (--info).
 * Returns 0, or EOF on a write error. */
int tool_fputs_escaped(const char *text, FILE *fp);

/* The text of fmt and ap (malloc'd), or NULL when out of memory. */
char *tool_vformat(const char *fmt, va_list ap);

/* vsnprintf into err (nothing when err is NULL or err_size 0): the "cause" texts of the tools. */
void tool_set_err(char *err, size_t err_size, const char *fmt, ...) TOOL_PRINTF(3, 4);

#endif
