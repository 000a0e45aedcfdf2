/* tool_exr_bands.c - decoding the pixels of an opened OpenEXR part band by band for tool_stream (see
 * tool_exr.h, tool_exr_producer): chunk by chunk from any number of threads (OpenEXRCore allows concurrent
 * reads of one context), each chunk straight into planar buffers of the channel's own type. The decode
 * pipelines are kept between chunks (exr_decoding_update), one per decoding thread at most, so that
 * OpenEXRCore's packed, unpacked and scratch buffers are allocated once, not per chunk. */
#include "tool_exr.h"
#include "tool_exr_private.h"
#include "tool_exr_direct.h"

#include "tool_msg.h"
#include "tool_status.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#ifndef __wasi__ /* the WebAssembly build has no threads */
#include <pthread.h>
#endif

/* ---- The decode pipelines kept between chunks ------------------------------------------------------ */

/* A pipeline made by exr_decoding_initialize for one chunk and moved on to the next by
 * exr_decoding_update; it is not moved in memory once made (OpenEXRCore may point into it). */
typedef struct exr_pipe {
    struct exr_pipe *next;
    int made;
    exr_decode_pipeline_t d;
} exr_pipe;

/* The pipelines not in use: a decode takes one (or makes one) and gives it back, so there are at most as
 * many as chunks were decoded at the same time. */
typedef struct exr_pipes {
#ifndef __wasi__
    pthread_mutex_t mu;
#endif
    exr_pipe *free;
} exr_pipes;

static exr_pipe *pipe_take(exr_pipes *ps)
{
    exr_pipe *p;
#ifndef __wasi__
    pthread_mutex_lock(&ps->mu);
#endif
    p = ps->free;
    if (p)
        ps->free = p->next;
#ifndef __wasi__
    pthread_mutex_unlock(&ps->mu);
#endif
    return p ? p : calloc(1, sizeof *p);
}

static void pipe_give(exr_pipes *ps, exr_pipe *p)
{
#ifndef __wasi__
    pthread_mutex_lock(&ps->mu);
#endif
    p->next = ps->free;
    ps->free = p;
#ifndef __wasi__
    pthread_mutex_unlock(&ps->mu);
#endif
}

/* A pipeline that failed is not used again: destroyed, to be made anew. */
static void pipe_reset(exr_const_context_t ctx, exr_pipe *p)
{
    if (p->made)
        exr_decoding_destroy(ctx, &p->d);
    memset(&p->d, 0, sizeof p->d);
    p->made = 0;
}

static void pipes_free(exr_const_context_t ctx, exr_pipes *ps)
{
    while (ps && ps->free) {
        exr_pipe *p = ps->free;
        ps->free = p->next;
        pipe_reset(ctx, p);
        free(p);
    }
#ifndef __wasi__
    if (ps)
        pthread_mutex_destroy(&ps->mu);
#endif
    free(ps);
}

/* ---- Streaming --------------------------------------------------------------------------------- */

typedef struct exr_reader {
    exr_const_context_t ctx;
    int part;
    const tool_exr_part_info *info;
    uint32_t width, height, band_rows;
    int tiled;
    uint32_t tiles_x;
    size_t channel_count;
    unsigned char *needed;
    size_t *offset;   /* byte offset of each needed channel's buffer in a slot */
    int *bytes;       /* bytes per sample */
    /* direct: a compressed chunk is decompressed straight into the slot (OpenEXRCore's unpacked layout:
     * per line, every channel in file order), the planes point into it and nothing is copied; the
     * pipelines then hold no unpacked buffer. px_bytes: the bytes of a pixel over all channels, px_off[c]:
     * channel c's bytes before it in that pixel (times the width: its offset in a line). */
    int direct;
    size_t px_bytes;
    size_t *px_off;
    exr_pipes *pipes;
} exr_reader;

static int sample_bytes(int pixel_type)
{
    return pixel_type == EXR_PIXEL_HALF ? 2 : 4;
}

static uint32_t sample_type(int pixel_type)
{
    switch (pixel_type) {
    case EXR_PIXEL_HALF: return POLVIS_SAMPLE_HALF;
    case EXR_PIXEL_FLOAT: return POLVIS_SAMPLE_FLOAT;
    default: return POLVIS_SAMPLE_UINT;
    }
}

static int32_t floor_mod(int32_t a, int32_t m)
{
    int32_t r = a % m;
    return r < 0 ? r + m : r;
}

/* Number of samples of a channel with x sampling xs in the columns [x0, x0 + w). */
static uint32_t sampled_count(int32_t x0, uint32_t w, int32_t xs)
{
    uint32_t n = 0, i;
    if (xs <= 1)
        return w;
    for (i = 0; i < w; i++)
        if (floor_mod((int32_t)((int64_t)x0 + i), xs) == 0)
            n++;
    return n;
}

/* A B44/B44A chunk that did not compress is stored raw: its lines one after the other, each holding
 * the channels in file order (little-endian samples; subsampled channels only on their lines).
 * OpenEXRCore 3.1 decodes such chunks wrongly (scrambled rows of multi-row chunks, or a spurious
 * out-of-memory error), so they are unpacked here. y0 is the chunk's first line (file coordinates),
 * x0 its first column. */
static int decode_raw_chunk(const exr_reader *r, const exr_chunk_info_t *ci, int32_t y0, int32_t x0,
                            unsigned char *buf, uint32_t row, uint32_t x_off, char *err, size_t err_size,
                            const char *where)
{
    const tool_exr_part_info *p = r->info;
    uint64_t expect = 0;
    unsigned char *raw;
    const unsigned char *q;
    exr_result_t rv;
    int32_t yy;
    size_t c;

    for (yy = 0; yy < ci->height; yy++)
        for (c = 0; c < r->channel_count; c++) {
            const tool_exr_channel_info *ch = &p->channels[c];
            if (ch->y_sampling < 1 || ch->x_sampling < 1) {
                tool_set_err(err, err_size, "cannot decode %s: bad channel sampling", where);
                return TOOL_EXIT_INPUT;
            }
            if (floor_mod((int32_t)((int64_t)y0 + yy), ch->y_sampling) != 0)
                continue;
            expect += (uint64_t)sampled_count(x0, (uint32_t)ci->width, ch->x_sampling) * (uint64_t)r->bytes[c];
        }
    if (expect != ci->packed_size) {
        tool_set_err(err, err_size, "cannot decode %s: corrupt data (raw chunk of %llu bytes, expected %llu)",
                     where, (unsigned long long)ci->packed_size, (unsigned long long)expect);
        return TOOL_EXIT_INPUT;
    }
    raw = malloc(expect ? (size_t)expect : 1);
    if (!raw) {
        tool_set_err(err, err_size, "out of memory");
        return TOOL_EXIT_INTERNAL;
    }
    rv = exr_read_chunk(r->ctx, r->part, ci, raw);
    if (rv != EXR_ERR_SUCCESS) {
        free(raw);
        tool_set_err(err, err_size, "cannot read %s: %s", where, exr_get_default_error_message(rv));
        return rv == EXR_ERR_OUT_OF_MEMORY ? TOOL_EXIT_INTERNAL : TOOL_EXIT_INPUT;
    }
    q = raw;
    for (yy = 0; yy < ci->height; yy++)
        for (c = 0; c < r->channel_count; c++) {
            const tool_exr_channel_info *ch = &p->channels[c];
            uint32_t n, i;
            int bpe = r->bytes[c];
            if (floor_mod((int32_t)((int64_t)y0 + yy), ch->y_sampling) != 0)
                continue;
            n = sampled_count(x0, (uint32_t)ci->width, ch->x_sampling);
            if (r->needed[c]) { /* needed channels have sampling 1 1 (checked), so n == width */
                unsigned char *dst = buf + r->offset[c] + ((size_t)(row + (uint32_t)yy) * r->width + x_off) * (size_t)bpe;
                for (i = 0; i < n; i++, q += bpe, dst += bpe) {
                    if (bpe == 2) {
                        uint16_t v = (uint16_t)(q[0] | (q[1] << 8));
                        memcpy(dst, &v, 2);
                    } else {
                        uint32_t v = (uint32_t)q[0] | ((uint32_t)q[1] << 8) | ((uint32_t)q[2] << 16) |
                                     ((uint32_t)q[3] << 24);
                        memcpy(dst, &v, 4);
                    }
                }
            } else {
                q += (size_t)n * (size_t)bpe;
            }
        }
    free(raw);
    return 0;
}

/* Runs pipeline d (made: *made; else made here) on one chunk into the band buffer (direct: straight
 * into it in the unpacked layout). */
static int decode_pipe(const exr_reader *r, const exr_chunk_info_t *ci, exr_decode_pipeline_t *d, int *made,
                       unsigned char *buf, uint32_t row, uint32_t x_off, int direct, char *err,
                       size_t err_size, const char *where)
{
    exr_result_t rv;
    int c;

    rv = *made ? exr_decoding_update(r->ctx, r->part, ci, d) : exr_decoding_initialize(r->ctx, r->part, ci, d);
    *made = 1;
    if (rv != EXR_ERR_SUCCESS)
        goto fail;
    if ((size_t)d->channel_count != r->channel_count) {
        rv = EXR_ERR_CORRUPT_CHUNK;
        goto fail;
    }
    for (c = 0; c < d->channel_count; c++) {
        exr_coding_channel_info_t *ch = &d->channels[c];
        if (!r->needed[c]) {
            ch->decode_to_ptr = NULL;
            continue;
        }
        if (ch->width != ci->width || ch->height != ci->height) {
            rv = EXR_ERR_CORRUPT_CHUNK;
            goto fail;
        }
        ch->user_bytes_per_element = ch->bytes_per_element;
        ch->user_data_type = ch->data_type;
        ch->user_pixel_stride = ch->bytes_per_element;
        ch->user_line_stride = (int32_t)(r->width * (uint32_t)ch->bytes_per_element);
        ch->decode_to_ptr = buf + r->offset[c] +
                            ((size_t)row * r->width + x_off) * (size_t)ch->bytes_per_element;
    }
    rv = exr_decoding_choose_default_routines(r->ctx, r->part, d);
    if (rv != EXR_ERR_SUCCESS)
        goto fail;
    if (direct)
        rv = tool_exr_run_into(r->ctx, r->part, d, buf, (size_t)ci->unpacked_size);
    else
        rv = exr_decoding_run(r->ctx, r->part, d);
    if (rv == EXR_ERR_OUT_OF_MEMORY) {
        /* the buffers of a sane chunk are small and allocated by now: a decompressor that runs out of
         * memory was handed corrupt data (e.g. a PIZ Huffman table claiming a huge size) */
        tool_set_err(err, err_size, "cannot decode %s: corrupt data (the decoder failed to allocate memory)",
                     where);
        return TOOL_EXIT_INPUT;
    }
    if (rv != EXR_ERR_SUCCESS)
        goto fail;
    return 0;
fail:
    if (rv == EXR_ERR_FEATURE_NOT_IMPLEMENTED) {
        char ver[64];
        tool_exr_version(ver, sizeof ver);
        tool_set_err(err, err_size, "cannot decode %s: %s compression is not supported by %s", where,
                     tool_exr_compression_name(r->info->compression), ver);
        return TOOL_EXIT_INPUT;
    }
    tool_set_err(err, err_size, "cannot decode %s: %s", where, exr_get_default_error_message(rv));
    return rv == EXR_ERR_OUT_OF_MEMORY ? TOOL_EXIT_INTERNAL : TOOL_EXIT_INPUT;
}

/* Decodes one chunk into the band buffer: its first row (file line y0) is row `row` of the band, its
 * first column is column `x_off` of the data window; with a pipeline of the reader's. */
static int decode_one(const exr_reader *r, const exr_chunk_info_t *ci, int32_t y0, unsigned char *buf,
                      uint32_t row, uint32_t x_off, int direct, char *err, size_t err_size, const char *where)
{
    exr_pipe *pp;
    int st;

    /* the memory budget (budget.c) allows a packed chunk of up to twice its unpacked size: a writer
     * stores a chunk raw when compression does not pay, so a larger one is corrupt */
    if (ci->packed_size > 2u * ci->unpacked_size + 4096u) {
        tool_set_err(err, err_size, "cannot decode %s: corrupt data (a packed chunk of %llu bytes for %llu "
                     "unpacked)", where, (unsigned long long)ci->packed_size,
                     (unsigned long long)ci->unpacked_size);
        return TOOL_EXIT_INPUT;
    }
    if ((r->info->compression == EXR_COMPRESSION_B44 || r->info->compression == EXR_COMPRESSION_B44A) &&
        ci->packed_size == ci->unpacked_size)
        return decode_raw_chunk(r, ci, y0, r->info->data_window[0] + (int32_t)x_off, buf, row, x_off, err,
                                err_size, where);
    pp = pipe_take(r->pipes);
    if (!pp) {
        tool_set_err(err, err_size, "out of memory");
        return TOOL_EXIT_INTERNAL;
    }
    st = decode_pipe(r, ci, &pp->d, &pp->made, buf, row, x_off, direct, err, err_size, where);
    if (st)
        pipe_reset(r->ctx, pp);
    pipe_give(r->pipes, pp);
    return st;
}

/* The planes of a band in buf: planar (each needed channel's rows one after the other, at offset[c]) or,
 * direct, OpenEXRCore's unpacked lines (a line holds every channel in file order). */
static void set_planes(const exr_reader *r, unsigned char *buf, polvis_plane *planes, int direct)
{
    size_t c;
    for (c = 0; c < r->channel_count; c++) {
        if (!r->needed[c])
            continue;
        planes[c].data = buf + (direct ? r->px_off[c] * r->width : r->offset[c]);
        planes[c].x_stride = r->bytes[c];
        planes[c].y_stride = (ptrdiff_t)r->width * (direct ? (ptrdiff_t)r->px_bytes : r->bytes[c]);
        planes[c].type = sample_type(r->info->channels[c].pixel_type);
        planes[c].reserved = 0;
    }
}

static int exr_decode_band(void *ctxp, uint32_t band, void *bufp, polvis_plane *planes, char *err,
                           size_t err_size)
{
    const exr_reader *r = ctxp;
    unsigned char *buf = bufp;
    uint32_t y0 = band * r->band_rows;
    uint32_t rows = r->height - y0 < r->band_rows ? r->height - y0 : r->band_rows;
    int32_t file_y = r->info->data_window[1] + (int32_t)y0;
    exr_chunk_info_t ci;
    exr_result_t rv;
    char where[96];
    size_t c;
    int st, direct;

    if (!r->tiled) {
        snprintf(where, sizeof where, "the chunk at y=%d", (int)file_y);
        rv = exr_read_scanline_chunk_info(r->ctx, r->part, file_y, &ci);
        if (rv != EXR_ERR_SUCCESS) {
            tool_set_err(err, err_size, "cannot read %s: %s", where, exr_get_default_error_message(rv));
            return rv == EXR_ERR_OUT_OF_MEMORY ? TOOL_EXIT_INTERNAL : TOOL_EXIT_INPUT;
        }
        if (ci.start_y != file_y || ci.height != (int32_t)rows || ci.width != (int32_t)r->width) {
            tool_set_err(err, err_size, "cannot read %s: inconsistent chunk geometry", where);
            return TOOL_EXIT_INPUT;
        }
        /* a chunk stored raw (packed as large as unpacked) is read planar, as OpenEXRCore then decodes
         * it from its packed buffer */
        direct = r->direct && ci.packed_size != ci.unpacked_size &&
                 ci.unpacked_size == (uint64_t)rows * r->width * r->px_bytes;
        set_planes(r, buf, planes, direct);
        return decode_one(r, &ci, file_y, buf, 0, 0, direct, err, err_size, where);
    }
    set_planes(r, buf, planes, 0);
    for (c = 0; c < r->tiles_x; c++) {
        int tx = (int)c, ty = (int)band;
        snprintf(where, sizeof where, "the tile (%d, %d) at y=%d", tx, ty, (int)file_y);
        rv = exr_read_tile_chunk_info(r->ctx, r->part, tx, ty, 0, 0, &ci);
        if (rv != EXR_ERR_SUCCESS) {
            tool_set_err(err, err_size, "cannot read %s: %s", where, exr_get_default_error_message(rv));
            return rv == EXR_ERR_OUT_OF_MEMORY ? TOOL_EXIT_INTERNAL : TOOL_EXIT_INPUT;
        }
        {
            uint32_t xs = (uint32_t)tx * r->info->tile_w;
            uint32_t ew = r->width - xs < r->info->tile_w ? r->width - xs : r->info->tile_w;
            /* for tiles, start_x and start_y are the tile column and row */
            if (ci.start_x != tx || ci.start_y != ty || ci.height != (int32_t)rows ||
                ci.width != (int32_t)ew) {
                tool_set_err(err, err_size, "cannot read %s: inconsistent tile geometry", where);
                return TOOL_EXIT_INPUT;
            }
            st = decode_one(r, &ci, file_y, buf, 0, xs, 0, err, err_size, where);
        }
        if (st)
            return st;
    }
    return 0;
}

/* Whether r's compressed chunks can be decompressed straight into the slots (exr_reader: direct): scan
 * lines (a band of tiles is not one unpacked buffer), every channel sampled 1 1 (a line then holds every
 * channel), a decompressor that writes the unpacked buffer (not B44, whose raw chunks are unpacked here)
 * and a little-endian machine (the unpacked samples are the file's). Sets px_off and px_bytes. */
static int can_direct(exr_reader *r, const tool_exr_part_info *p)
{
    size_t c;
    int subsampled = 0;
    r->px_bytes = 0;
    for (c = 0; c < p->channel_count; c++) {
        subsampled |= p->channels[c].x_sampling != 1 || p->channels[c].y_sampling != 1;
        r->px_off[c] = r->px_bytes;
        r->px_bytes += (size_t)r->bytes[c];
    }
    return tool_exr_direct_ok(r->tiled, p->compression, subsampled);
}

int tool_exr_producer(const tool_exr_file *f, int part, const unsigned char *needed, tool_producer *out,
                      char *err, size_t err_size)
{
    const tool_exr_part_info *p = tool_exr_get_part(f, part);
    exr_reader *r;
    size_t c, off = 0;
    exr_chunk_info_t ci;

    memset(out, 0, sizeof *out);
    r = calloc(1, sizeof *r);
    if (!r || !p)
        goto oom;
    r->ctx = f->ctx;
    r->part = part;
    r->info = p;
    r->width = (uint32_t)((int64_t)p->data_window[2] - p->data_window[0] + 1);
    r->height = (uint32_t)((int64_t)p->data_window[3] - p->data_window[1] + 1);
    r->channel_count = p->channel_count;
    r->needed = calloc(p->channel_count + 1, 1);
    r->offset = calloc(p->channel_count + 1, sizeof *r->offset);
    r->bytes = calloc(p->channel_count + 1, sizeof *r->bytes);
    r->px_off = calloc(p->channel_count + 1, sizeof *r->px_off);
    r->pipes = calloc(1, sizeof *r->pipes);
    if (!r->needed || !r->offset || !r->bytes || !r->px_off || !r->pipes)
        goto oom;
#ifndef __wasi__
    if (pthread_mutex_init(&r->pipes->mu, NULL) != 0) {
        free(r->pipes);
        r->pipes = NULL;
        goto oom;
    }
#endif
    if (p->storage == TOOL_EXR_TILED) {
        r->tiled = 1;
        r->band_rows = p->tile_h < r->height ? p->tile_h : r->height;
        r->tiles_x = (uint32_t)(((uint64_t)r->width + p->tile_w - 1) / p->tile_w);
    } else {
        int32_t lpc = 0;
        exr_result_t rv = exr_get_scanlines_per_chunk(f->ctx, part, &lpc);
        if (rv != EXR_ERR_SUCCESS || lpc < 1) {
            tool_set_err(err, err_size, "corrupt header: bad scanlines per chunk");
            out->ctx = r;
            tool_exr_producer_free(out);
            return TOOL_EXIT_INPUT;
        }
        r->band_rows = (uint32_t)lpc < r->height ? (uint32_t)lpc : r->height;
    }
    for (c = 0; c < p->channel_count; c++) {
        r->needed[c] = needed[c] ? 1 : 0;
        r->bytes[c] = sample_bytes(p->channels[c].pixel_type);
        if (!r->needed[c])
            continue;
        r->offset[c] = off;
        off += ((size_t)r->width * r->band_rows * (size_t)r->bytes[c] + 15u) & ~(size_t)15u;
    }
    r->direct = can_direct(r, p);
    if (r->direct && (size_t)r->width * r->band_rows * r->px_bytes > off)
        off = (size_t)r->width * r->band_rows * r->px_bytes;
    /* Read one chunk's info here, on one thread: it makes OpenEXRCore load the chunk offset table
     * before the worker threads start. Its failure is reported by the decode of that band. */
    if (r->tiled)
        (void)exr_read_tile_chunk_info(f->ctx, part, 0, 0, 0, 0, &ci);
    else
        (void)exr_read_scanline_chunk_info(f->ctx, part, p->data_window[1], &ci);

    out->width = r->width;
    out->height = r->height;
    out->band_rows = r->band_rows;
    out->plane_count = p->channel_count;
    out->slot_bytes = off;
    out->decode = exr_decode_band;
    out->ctx = r;
    return 0;
oom:
    if (r) {
        free(r->needed);
        free(r->offset);
        free(r->bytes);
        free(r->px_off);
        if (r->pipes)
            pipes_free(r->ctx, r->pipes);
        free(r);
    }
    tool_set_err(err, err_size, "out of memory");
    return TOOL_EXIT_INTERNAL;
}

void tool_exr_producer_free(tool_producer *p)
{
    exr_reader *r;
    if (!p || !p->ctx)
        return;
    r = p->ctx;
    free(r->needed);
    free(r->offset);
    free(r->bytes);
    free(r->px_off);
    pipes_free(r->ctx, r->pipes);
    free(r);
    p->ctx = NULL;
}
