/* cli_png.h - PNG writing (libpng) for polvis-c. Internal to cli/.
 *
 * Output files are opened with tool_output (tools/common/tool_output.h: temporary file + fsync +
 * rename, nothing partial under the final name).
 *
 * Functions that can fail return 0, or a tool status (TOOL_EXIT_OUTPUT, TOOL_EXIT_INTERNAL for out of
 * memory), and write a one-line cause (without the file name) into err.
 */
#ifndef CLI_PNG_H
#define CLI_PNG_H
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "tool_output.h"

typedef struct cli_png_text {
    const char *key;
    const char *value;
} cli_png_text;

typedef struct cli_png cli_png;

/* zlib level of the image data (--png-level); see cli_png_set_level. */
#define CLI_PNG_LEVEL_DEFAULT 4
/* Rows of at most this many raw bytes (at least one row) make one deflate job. */
#define CLI_PNG_JOB_BYTES (128u * 1024u)

/* The image data is not written by libpng: the rows are cut into jobs of CLI_PNG_JOB_BYTES, each job
 * is filtered (libpng's heuristic: per row the filter of least sum of |signed byte|, the previous row of
 * the first row being the job's context row) and deflated on its own (raw deflate, the last 32 KiB of the
 * preceding filtered rows as dictionary, a full flush at its end), as pigz does; the jobs are written in
 * order, one IDAT chunk each, inside one zlib stream whose Adler-32 is combined from the jobs'
 * (adler32_combine). So the bytes of a file depend on the image and the level only, not on the thread
 * count, and up to `threads` jobs of each PNG are deflated at the same time. */
/* Threads deflating PNG jobs (process-wide; 1: in the calling thread). Call before the first PNG. */
void cli_png_set_threads(unsigned threads);
/* The jobs of a PNG `width` pixels wide: bytes per row, rows per job, context rows kept for the next
 * job (the previous row and a 32 KiB dictionary). Each job holds (ctx_max + job_rows) rows, as many
 * filtered rows (plus the filter byte each) and its deflate output; budget.c counts them (cli_png_memory). */
void cli_png_job_geometry(uint32_t width, size_t *rowbytes, uint32_t *job_rows, uint32_t *ctx_max);
/* Jobs in flight (idat_submit): with one thread, the one being filled; else at most `limit` pending after
 * a submit plus the one being filled, limit = threads while fewer PNGs than threads are open, else 1. */
/* zlib level 0..9 of later PNGs. */
void cli_png_set_level(int level);

/* Starts an 8-bit RGB PNG (no alpha) of width x height on fp: sRGB chunk (intent 0), gAMA 45455, cHRM of
 * sRGB, the given tEXt chunks in order, the zlib level of cli_png_set_level, no tIME. */
int cli_png_begin(cli_png **png, FILE *fp, uint32_t width, uint32_t height, const cli_png_text *text,
                  size_t text_count, char *err, size_t err_size);
/* Writes `rows` rows of 3 * width bytes, row r at rgb + r * stride. */
int cli_png_rows(cli_png *png, const uint8_t *rgb, ptrdiff_t stride, uint32_t rows, char *err,
                 size_t err_size);
/* Finishes the PNG (IEND). All rows must have been written. */
int cli_png_end(cli_png *png, char *err, size_t err_size);
void cli_png_destroy(cli_png *png); /* NULL: no-op */

/* A whole image to a file through tool_output (temporary file + rename); for keys and contact sheets. */
int cli_png_write_file(const char *path, const uint8_t *rgb, uint32_t width, uint32_t height,
                       const cli_png_text *text, size_t text_count, char *err, size_t err_size);

/* "libpng 1.6.39" style version of the linked libpng. */
void cli_png_version(char *buf, size_t size);

#endif
