/* tool_tile.h - a contact sheet tile held deflated (tools/draw): its RGB8 rows appended one at a time as
 * the plot streams in (tool_plot), then read back one at a time, in order, when the sheet is written
 * (tool_sheet). Each row is stored as PNG's Sub filter makes it (every byte less the one three to its
 * left) and deflated into a growing buffer with a 1 KiB window, so a tile of a smooth plot takes about a
 * sixth of its 3 * width * height bytes, and the 36 tiles of --all (up to 512 x 512 each) no longer
 * hold 28 MiB while the plots are rendered. */
#ifndef TOOL_TILE_H
#define TOOL_TILE_H
#include <stddef.h>
#include <stdint.h>

/* The most a tile holds besides its deflated rows (at most its raw 3 * width * height bytes, and a few
 * bytes a block more for rows that do not compress): the zlib stream and one row of 512 pixels. */
#define TOOL_TILE_STATE_BYTES (32u << 10)

typedef struct tool_tile {
    uint32_t width, height; /* pixels; 0 x 0: no tile */
    uint32_t rows;          /* rows appended (writing), or read (reading) */
    uint32_t written;       /* reading: the rows appended (the rest read as black) */
    int reading;            /* 0 writing, 1 reading */
    int failed;             /* out of memory or a corrupt stream: its rows read as black */
    unsigned char *z;       /* the deflated rows */
    size_t z_len, z_cap;
    void *strm;             /* the z_stream of the writing or reading in progress, or NULL */
    uint8_t *row;           /* one row (3 * width bytes) */
} tool_tile;

/* A tile of width x height pixels with no rows yet. 0 or -1 (out of memory, a zero side). */
int tool_tile_begin(tool_tile *t, uint32_t width, uint32_t height);
/* Appends the next row (3 * width bytes); rows past the height are ignored. 0 or -1 (out of memory). */
int tool_tile_add_row(tool_tile *t, const uint8_t *rgb);
/* Row y of the tile, read in order (y = 0, 1, ...: each row once, or the last again); rows never
 * appended are black. NULL (the tile's `failed` set) when out of memory or asked out of order. The first
 * read ends the writing. */
const uint8_t *tool_tile_row(tool_tile *t, uint32_t y);
void tool_tile_free(tool_tile *t); /* NULL or empty: no-op */

#endif
