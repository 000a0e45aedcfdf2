/* tool_sheet.c - the contact sheet of the tools (see tool_sheet.h), made row by row: the title and the
 * captions are drawn once into strips, and each row of the sheet is put together from them and from the
 * tiles' rows (images, or tiles held deflated read in order), so the whole sheet is never in memory, also
 * when it is written as a PNG. */
#include "tool_sheet.h"

#include "tool_font.h"
#include "tool_status.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Layout: black background; a 14-px title strip (text at x = 4); then rows of cells separated by 4-px
 * gutters. Every cell is as large as the largest tile; a tile is centred horizontally in its cell and
 * top-aligned; its caption (truncated with ".." to the cell width) sits in a 14-px strip below the cell.
 * Width = 4 + cols * (cell_w + 4) (at least the title's width + 8); height = 14 + 4 + rows * (cell_h +
 * 14 + 4). Sides above 32768 are refused (-1). */
enum { SHEET_GUTTER = 4 };

/* The tiles are images (tiles) or held deflated (packed). */
static int sheet_begin(tool_sheet *s, const tool_rgb8 *const *tiles, tool_tile *const *packed, const char *const *captions,
                       uint32_t cols, uint32_t rows, const char *title)
{
    uint64_t cw = 0, ch = 0, w, h, n, i;
    uint64_t lh = TOOL_LABEL_HEIGHT;
    if (!s)
        return -1;
    memset(s, 0, sizeof *s);
    if ((!tiles && !packed) || cols == 0 || rows == 0 || cols > TOOL_RGB8_MAX_SIDE || rows > TOOL_RGB8_MAX_SIDE)
        return -1;
    n = (uint64_t)cols * rows;
    for (i = 0; i < n; i++) {
        uint32_t tw = 0, th = 0;
        if (tiles && tiles[i] && tiles[i]->pixels)
            tw = tiles[i]->width, th = tiles[i]->height;
        else if (packed && packed[i] && packed[i]->row)
            tw = packed[i]->width, th = packed[i]->height;
        if (tw > cw)
            cw = tw;
        if (th > ch)
            ch = th;
    }
    /* title strip, gutter, then per row: the tile cell, its caption strip, a gutter */
    w = SHEET_GUTTER + (uint64_t)cols * (cw + SHEET_GUTTER);
    if (title && (uint64_t)tool_text_width(title, 1) + 2 * TOOL_LABEL_MARGIN_X > w)
        w = (uint64_t)tool_text_width(title, 1) + 2 * TOOL_LABEL_MARGIN_X; /* widen rather than truncate */
    h = lh + SHEET_GUTTER + (uint64_t)rows * (ch + lh + SHEET_GUTTER);
    if (w > TOOL_RGB8_MAX_SIDE || h > TOOL_RGB8_MAX_SIDE)
        return -1;
    s->width = (uint32_t)w;
    s->height = (uint32_t)h;
    s->cols = cols;
    s->rows = rows;
    s->cell_w = (uint32_t)cw;
    s->cell_h = (uint32_t)ch;
    s->tiles = tiles;
    s->packed = packed;
    s->captions = calloc((size_t)n, sizeof *s->captions);
    if (!s->captions || tool_rgb8_alloc(&s->title, (uint32_t)w, (uint32_t)lh, tool_black) != 0)
        goto oom;
    if (title)
        tool_draw_text_fit(&s->title, TOOL_LABEL_MARGIN_X, TOOL_LABEL_MARGIN_Y, 1, title,
                           (uint32_t)w - 2 * TOOL_LABEL_MARGIN_X, tool_white);
    for (i = 0; captions && cw && i < n; i++) {
        if (!captions[i])
            continue;
        if (tool_rgb8_alloc(&s->captions[i], (uint32_t)cw, (uint32_t)lh, tool_black) != 0)
            goto oom;
        tool_draw_text_fit(&s->captions[i], 0, TOOL_LABEL_MARGIN_Y, 1, captions[i], (uint32_t)cw, tool_white);
    }
    return 0;
oom:
    tool_sheet_end(s);
    return -1;
}

int tool_sheet_begin(tool_sheet *s, const tool_rgb8 *const *tiles, const char *const *captions, uint32_t cols,
                     uint32_t rows, const char *title)
{
    return sheet_begin(s, tiles, NULL, captions, cols, rows, title);
}

int tool_sheet_begin_tiles(tool_sheet *s, tool_tile *const *tiles, const char *const *captions, uint32_t cols,
                           uint32_t rows, const char *title)
{
    return sheet_begin(s, NULL, tiles, captions, cols, rows, title);
}

/* Row `in` of tile i (NULL: none, or a packed tile that failed, which tool_sheet_png reports), its width. */
static const uint8_t *tile_row(const tool_sheet *s, size_t i, uint32_t in, uint32_t *w)
{
    if (s->packed) {
        tool_tile *t = s->packed[i];
        *w = t ? t->width : 0;
        return t && t->row && in < t->height ? tool_tile_row(t, in) : NULL;
    }
    *w = s->tiles[i] ? s->tiles[i]->width : 0;
    return s->tiles[i] && s->tiles[i]->pixels && in < s->tiles[i]->height
               ? s->tiles[i]->pixels + (size_t)in * s->tiles[i]->width * 3 : NULL;
}

void tool_sheet_row(const tool_sheet *s, uint32_t y, uint8_t *rgb)
{
    uint32_t lh = TOOL_LABEL_HEIGHT, band = s->cell_h + lh + SHEET_GUTTER, r, in, c;
    memset(rgb, 0, (size_t)s->width * 3);
    if (y < lh) {
        memcpy(rgb, s->title.pixels + (size_t)y * s->width * 3, (size_t)s->width * 3);
        return;
    }
    if (y < lh + SHEET_GUTTER || y >= s->height)
        return;
    r = (y - lh - SHEET_GUTTER) / band;
    in = (y - lh - SHEET_GUTTER) % band; /* the row within the cell, its caption strip and gutter */
    if (in >= s->cell_h + lh)
        return;
    for (c = 0; c < s->cols; c++) {
        size_t i = (size_t)r * s->cols + c;
        uint8_t *cell = rgb + ((size_t)SHEET_GUTTER + (size_t)c * (s->cell_w + SHEET_GUTTER)) * 3;
        const uint8_t *t;
        uint32_t tw;
        if (in >= s->cell_h) { /* the caption strip */
            if (s->captions[i].pixels)
                memcpy(cell, s->captions[i].pixels + (size_t)(in - s->cell_h) * s->cell_w * 3, (size_t)s->cell_w * 3);
        } else if ((t = tile_row(s, i, in, &tw)) != NULL) { /* centred horizontally, top-aligned */
            memcpy(cell + (size_t)((s->cell_w - tw) / 2) * 3, t, (size_t)tw * 3);
        }
    }
}

void tool_sheet_end(tool_sheet *s)
{
    size_t i, n;
    if (!s)
        return;
    n = s->captions ? (size_t)s->cols * s->rows : 0;
    for (i = 0; i < n; i++)
        tool_rgb8_free(&s->captions[i]);
    free(s->captions);
    tool_rgb8_free(&s->title);
    memset(s, 0, sizeof *s);
}

int tool_contact_sheet(const tool_rgb8 *const *tiles, const char *const *captions, uint32_t cols, uint32_t rows,
                       const char *title, tool_rgb8 *out)
{
    tool_sheet s;
    uint32_t y;
    if (!out)
        return -1;
    memset(out, 0, sizeof *out);
    if (tool_sheet_begin(&s, tiles, captions, cols, rows, title) != 0)
        return -1;
    if (tool_rgb8_alloc(out, s.width, s.height, tool_black) != 0) {
        tool_sheet_end(&s);
        return -1;
    }
    for (y = 0; y < s.height; y++)
        tool_sheet_row(&s, y, out->pixels + (size_t)y * s.width * 3);
    tool_sheet_end(&s);
    return 0;
}

int tool_sheet_png(const tool_sheet *s, FILE *fp, const tool_png_text *text, size_t text_count, char *err,
                   size_t err_size)
{
    tool_png *png = NULL;
    uint8_t *row = malloc((size_t)s->width * 3);
    uint32_t y;
    int st = row ? tool_png_begin(&png, fp, s->width, s->height, text, text_count, err, err_size) : -1;
    if (!row)
        snprintf(err, err_size, "out of memory (contact sheet)"), st = TOOL_EXIT_INTERNAL;
    for (y = 0; !st && y < s->height; y++) {
        tool_sheet_row(s, y, row);
        st = tool_png_rows(png, row, 0, 1, err, err_size);
    }
    for (y = 0; !st && s->packed && y < s->cols * s->rows; y++)
        if (s->packed[y] && s->packed[y]->failed)
            snprintf(err, err_size, "out of memory (contact sheet)"), st = TOOL_EXIT_INTERNAL;
    if (!st)
        st = tool_png_end(png, err, err_size);
    tool_png_destroy(png);
    free(row);
    return st;
}
