/* tool_tile.c - a contact sheet tile held deflated (see tool_tile.h): zlib with a 1 KiB window and the
 * smallest hash (the state about 7 KiB while a tile is written, 8 KiB while read), level 1. */
#include "tool_tile.h"

#include <stdlib.h>
#include <string.h>
#include <zlib.h>

enum { TILE_WBITS = 10, TILE_MEMLEVEL = 2, TILE_LEVEL = 1 };

int tool_tile_begin(tool_tile *t, uint32_t width, uint32_t height)
{
    z_stream *zs;
    memset(t, 0, sizeof *t);
    if (width == 0 || height == 0)
        return -1;
    t->row = malloc((size_t)width * 3);
    zs = calloc(1, sizeof *zs);
    if (!t->row || !zs || deflateInit2(zs, TILE_LEVEL, Z_DEFLATED, TILE_WBITS, TILE_MEMLEVEL, Z_DEFAULT_STRATEGY) != Z_OK) {
        free(zs);
        free(t->row);
        t->row = NULL;
        return -1;
    }
    t->strm = zs;
    t->width = width;
    t->height = height;
    return 0;
}

/* Deflates n bytes (flush: Z_NO_FLUSH or Z_FINISH) into t->z, growing it. 0 or -1. */
static int tile_deflate(tool_tile *t, const uint8_t *in, size_t n, int flush)
{
    z_stream *zs = t->strm;
    int rc;
    zs->next_in = (Bytef *)in;
    zs->avail_in = (uInt)n;
    do {
        if (t->z_len == t->z_cap) {
            size_t cap = t->z_cap ? 2 * t->z_cap : 4096;
            unsigned char *z = realloc(t->z, cap);
            if (!z)
                return -1;
            t->z = z;
            t->z_cap = cap;
        }
        zs->next_out = t->z + t->z_len;
        zs->avail_out = (uInt)(t->z_cap - t->z_len);
        rc = deflate(zs, flush);
        t->z_len = t->z_cap - zs->avail_out;
        if (rc == Z_STREAM_ERROR)
            return -1;
    } while (zs->avail_in > 0 || (flush == Z_FINISH && rc != Z_STREAM_END));
    return 0;
}

int tool_tile_add_row(tool_tile *t, const uint8_t *rgb)
{
    size_t i, n = (size_t)t->width * 3;
    if (t->reading || !t->strm || t->rows >= t->height)
        return t->failed ? -1 : 0;
    for (i = 0; i < n; i++) /* PNG's Sub filter: bijective, and a smooth row becomes mostly small bytes */
        t->row[i] = (uint8_t)(rgb[i] - (i >= 3 ? rgb[i - 3] : 0));
    if (tile_deflate(t, t->row, n, Z_NO_FLUSH) != 0) {
        t->failed = 1;
        return -1;
    }
    t->rows++;
    return 0;
}

/* Ends the writing and starts the reading. 0 or -1. */
static int tile_start_reading(tool_tile *t)
{
    z_stream *zs = t->strm;
    int st = t->failed || !zs ? -1 : tile_deflate(t, NULL, 0, Z_FINISH);
    if (zs)
        deflateEnd(zs);
    t->reading = 1;
    t->strm = NULL;
    t->written = t->rows;
    t->rows = 0;
    if (st != 0) {
        free(zs);
        return -1;
    }
    memset(zs, 0, sizeof *zs);
    if (inflateInit2(zs, TILE_WBITS) != Z_OK) {
        free(zs);
        return -1;
    }
    zs->next_in = t->z;
    zs->avail_in = (uInt)t->z_len;
    t->strm = zs;
    return 0;
}

const uint8_t *tool_tile_row(tool_tile *t, uint32_t y)
{
    z_stream *zs;
    size_t i, n = (size_t)t->width * 3;
    if (!t->row || t->failed)
        return NULL;
    if (!t->reading && tile_start_reading(t) != 0) {
        t->failed = 1;
        return NULL;
    }
    if (y + 1 == t->rows && y < t->height)
        return t->row;
    if (y != t->rows || y >= t->height) {
        t->failed = 1;
        return NULL;
    }
    zs = t->strm;
    if (y >= t->written) {
        memset(t->row, 0, n);
    } else {
        zs->next_out = t->row;
        zs->avail_out = (uInt)n;
        if (inflate(zs, Z_SYNC_FLUSH) < 0 || zs->avail_out != 0) {
            t->failed = 1;
            return NULL;
        }
        for (i = 3; i < n; i++)
            t->row[i] = (uint8_t)(t->row[i] + t->row[i - 3]);
    }
    t->rows++;
    if (t->rows == t->height && zs) { /* the last row: the stream is done with */
        inflateEnd(zs);
        free(zs);
        t->strm = NULL;
    }
    return t->row;
}

void tool_tile_free(tool_tile *t)
{
    if (!t)
        return;
    if (t->strm) {
        if (t->reading)
            inflateEnd(t->strm);
        else
            deflateEnd(t->strm);
        free(t->strm);
    }
    free(t->z);
    free(t->row);
    memset(t, 0, sizeof *t);
}
