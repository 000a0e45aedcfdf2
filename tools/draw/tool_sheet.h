/* tool_sheet.h - the contact sheet of the tools (tools/draw): tiles in a grid under a title line, each
 * captioned; made row by row (tool_sheet_begin / _row / _end), so that a sheet is written to its PNG
 * without being held whole (tool_sheet_png), or as one image (tool_contact_sheet). */
#ifndef TOOL_SHEET_H
#define TOOL_SHEET_H
#include <stdint.h>
#include <stdio.h>

#include "tool_png.h"
#include "tool_raster.h"
#include "tool_tile.h"

typedef struct tool_sheet {
    uint32_t width, height;           /* the sheet's size */
    /* private: the grid, the borrowed tiles, the title and caption strips drawn once */
    uint32_t cols, rows, cell_w, cell_h;
    const tool_rgb8 *const *tiles;
    tool_tile *const *packed;
    tool_rgb8 title;
    tool_rgb8 *captions;
} tool_sheet;

/* A contact sheet of `rows` x `cols` tiles (row-major; a NULL tile is left blank), each with a caption
 * below it, under a title line; tiles may differ in size (each cell takes the largest). The tiles are
 * borrowed until tool_sheet_end. Returns 0 or -1 (out of memory, no tiles, a side over 32768). */
int tool_sheet_begin(tool_sheet *s, const tool_rgb8 *const *tiles, const char *const *captions, uint32_t cols,
                     uint32_t rows, const char *title);
/* The same with tiles held deflated (tool_tile.h), read as the rows are made: then the rows must be made
 * in order, once each (as tool_sheet_png does); a tile that fails reads as black (tool_sheet_png reports
 * it). */
int tool_sheet_begin_tiles(tool_sheet *s, tool_tile *const *tiles, const char *const *captions, uint32_t cols,
                           uint32_t rows, const char *title);
/* Row y (< s->height) of the sheet into rgb (3 * s->width bytes). */
void tool_sheet_row(const tool_sheet *s, uint32_t y, uint8_t *rgb);
void tool_sheet_end(tool_sheet *s); /* frees the strips; NULL or ended: no-op */
/* The sheet as one PNG on fp with these text chunks, row by row (never whole in memory). 0 or a status
 * (TOOL_EXIT_*), err its cause. */
int tool_sheet_png(const tool_sheet *s, FILE *fp, const tool_png_text *text, size_t text_count, char *err,
                   size_t err_size);

/* The whole sheet as one image (its rows one after the other). Returns 0 or -1. */
int tool_contact_sheet(const tool_rgb8 *const *tiles, const char *const *captions,
                       uint32_t cols, uint32_t rows, const char *title, tool_rgb8 *out);

#endif
