/* floor_decode.c - polvis-floor-decode: the decode floor of polvis-c (issue 11, `make bench`).
 *
 *   polvis-floor-decode [-j N] [--part I] [--skip NAME,...] FILE.exr...
 *
 * Decodes every chunk of one part (level 0 of tiled parts) of each file with OpenEXRCore, exactly as
 * polvis-c's reader does (exr_decoding_initialize for a thread's first chunk, exr_decoding_update for the
 * next ones, so that OpenEXRCore's buffers are reused; choose_default_routines / run, samples unpacked
 * in their stored type into a band buffer; a compressed scan-line chunk whose channels are all sampled
 * 1 1 is decompressed straight into the band buffer and not unpacked, by the reader's own
 * tools/exr/tool_exr_direct.c: on a little-endian machine for any compression but NONE, B44 and B44A),
 * on N threads that take chunks in order, and throws the pixels away. --skip leaves channels unpacked
 * (polvis-c does not unpack the channels it does not need, e.g. R,G,B,A of a Mitsuba render; the chunk
 * is decompressed whole either way). Linked against the same OpenEXRCore as polvis-c
 * (third_party/openexr.mk) and that one file of the tools' library.
 *
 * Prints one line per file on stdout:
 *   floor-decode: FILE WxH, C channels (U unpacked), K chunks, -jN: S s
 * where S is the wall time of the decoding (after the header is parsed). Nothing is checked or timed by
 * the tests beyond the exit status. Exit 0; 1 usage error; 2 a file that cannot be read or decoded.
 */
#include <openexr.h>

#include "tool_exr_direct.h"

#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define FLOOR_MAX_THREADS 64

typedef struct job {
    exr_const_context_t ctx;
    int part;
    int tiled;
    int chunks;
    int tiles_x;                /* tiled: tiles per row of level 0 */
    int32_t y0, lines;          /* scanline: first line, lines per chunk */
    const char *skip;           /* comma-separated channel names */
    int direct;                 /* compressed scan-line chunks are decompressed into the band buffer */
    pthread_mutex_t lock;
    int next;                   /* next chunk index to decode */
    int failed;
    char err[256];
} job;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int skipped(const char *list, const char *name)
{
    size_t n = strlen(name);
    const char *p = list;
    while (p && *p) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && strncmp(p, name, n) == 0)
            return 1;
        p = e ? e + 1 : NULL;
    }
    return 0;
}

static void fail(job *j, const char *what, int idx, exr_result_t rv)
{
    pthread_mutex_lock(&j->lock);
    if (!j->failed) {
        j->failed = 1;
        snprintf(j->err, sizeof j->err, "%s of chunk %d: %s", what, idx, exr_get_default_error_message(rv));
    }
    pthread_mutex_unlock(&j->lock);
}

/* Whether the part's compressed scan-line chunks are decompressed straight into the band buffer, as
 * polvis-c's reader does (tools/exr/tool_exr_direct.h). */
static int can_direct(exr_const_context_t ctx, int part, int tiled, const exr_attr_chlist_t *chl)
{
    exr_compression_t comp;
    int i, subsampled = 0;
    if (exr_get_compression(ctx, part, &comp) != EXR_ERR_SUCCESS)
        return 0;
    for (i = 0; i < chl->num_channels; i++)
        subsampled |= chl->entries[i].x_sampling != 1 || chl->entries[i].y_sampling != 1;
    return tool_exr_direct_ok(tiled, comp, subsampled);
}

static void *worker(void *arg)
{
    job *j = arg;
    unsigned char *buf = NULL;
    size_t cap = 0;
    exr_decode_pipeline_t d;
    int made = 0;
    memset(&d, 0, sizeof d);
    for (;;) {
        exr_chunk_info_t ci;
        exr_result_t rv;
        size_t need = 0, off = 0;
        int idx, c, direct;

        pthread_mutex_lock(&j->lock);
        idx = j->failed ? j->chunks : j->next++;
        pthread_mutex_unlock(&j->lock);
        if (idx >= j->chunks)
            break;
        if (j->tiled)
            rv = exr_read_tile_chunk_info(j->ctx, j->part, idx % j->tiles_x, idx / j->tiles_x, 0, 0, &ci);
        else
            rv = exr_read_scanline_chunk_info(j->ctx, j->part, j->y0 + idx * j->lines, &ci);
        if (rv != EXR_ERR_SUCCESS) {
            fail(j, "reading the info", idx, rv);
            break;
        }
        rv = made ? exr_decoding_update(j->ctx, j->part, &ci, &d) : exr_decoding_initialize(j->ctx, j->part, &ci, &d);
        made = 1;
        if (rv != EXR_ERR_SUCCESS) {
            fail(j, "initialising the decoder", idx, rv);
            break;
        }
        for (c = 0; c < d.channel_count; c++)
            need += (size_t)d.channels[c].width * (size_t)d.channels[c].height * d.channels[c].bytes_per_element;
        direct = j->direct && ci.packed_size != ci.unpacked_size && ci.unpacked_size == need;
        if (need > cap) {
            unsigned char *nb = realloc(buf, need ? need : 1);
            if (!nb) {
                fail(j, "allocating the band", idx, EXR_ERR_OUT_OF_MEMORY);
                break;
            }
            buf = nb;
            cap = need;
        }
        for (c = 0; c < d.channel_count; c++) {
            exr_coding_channel_info_t *ch = &d.channels[c];
            if (skipped(j->skip, ch->channel_name)) {
                ch->decode_to_ptr = NULL;
                continue;
            }
            ch->user_bytes_per_element = ch->bytes_per_element;
            ch->user_data_type = ch->data_type;
            ch->user_pixel_stride = ch->bytes_per_element;
            ch->user_line_stride = ch->width * ch->bytes_per_element;
            ch->decode_to_ptr = buf + off;
            off += (size_t)ch->width * (size_t)ch->height * ch->bytes_per_element;
        }
        rv = exr_decoding_choose_default_routines(j->ctx, j->part, &d);
        if (rv == EXR_ERR_SUCCESS)
            rv = direct ? tool_exr_run_into(j->ctx, j->part, &d, buf, need) : exr_decoding_run(j->ctx, j->part, &d);
        if (rv != EXR_ERR_SUCCESS) {
            fail(j, "decoding", idx, rv);
            break;
        }
    }
    if (made)
        exr_decoding_destroy(j->ctx, &d);
    free(buf);
    return NULL;
}

static void quiet(exr_const_context_t ctxt, exr_result_t code, const char *msg)
{
    (void)ctxt;
    (void)code;
    (void)msg;
}

static int decode_file(const char *path, int part, int threads, const char *skip)
{
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_context_t ctx = NULL;
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t *chl = NULL;
    pthread_t tid[FLOOR_MAX_THREADS];
    job j;
    int count = 0, i, unpacked = 0, started = 0, channels;
    double t0, t1;
    exr_result_t rv;

    init.error_handler_fn = quiet;
    rv = exr_start_read(&ctx, path, &init);
    if (rv != EXR_ERR_SUCCESS) {
        fprintf(stderr, "polvis-floor-decode: %s: %s\n", path, exr_get_default_error_message(rv));
        exr_finish(&ctx);
        return 2;
    }
    if (exr_get_count(ctx, &count) != EXR_ERR_SUCCESS || part < 0 || part >= count ||
        exr_get_storage(ctx, part, &storage) != EXR_ERR_SUCCESS ||
        exr_get_data_window(ctx, part, &dw) != EXR_ERR_SUCCESS ||
        exr_get_channels(ctx, part, &chl) != EXR_ERR_SUCCESS || !chl) {
        fprintf(stderr, "polvis-floor-decode: %s: no readable part %d\n", path, part);
        exr_finish(&ctx);
        return 2;
    }
    if (storage != EXR_STORAGE_SCANLINE && storage != EXR_STORAGE_TILED) {
        fprintf(stderr, "polvis-floor-decode: %s: part %d is deep\n", path, part);
        exr_finish(&ctx);
        return 2;
    }
    memset(&j, 0, sizeof j);
    j.ctx = ctx;
    j.part = part;
    j.tiled = storage == EXR_STORAGE_TILED;
    j.skip = skip;
    j.direct = can_direct(ctx, part, j.tiled, chl);
    {
        int64_t w = (int64_t)dw.max.x - dw.min.x + 1, h = (int64_t)dw.max.y - dw.min.y + 1;
        int32_t tw = 0, th = 0;
        if (j.tiled ? exr_get_tile_sizes(ctx, part, 0, 0, &tw, &th) != EXR_ERR_SUCCESS || tw < 1 || th < 1
                    : exr_get_scanlines_per_chunk(ctx, part, &j.lines) != EXR_ERR_SUCCESS || j.lines < 1) {
            fprintf(stderr, "polvis-floor-decode: %s: bad chunk layout\n", path);
            exr_finish(&ctx);
            return 2;
        }
        if (j.tiled) {
            j.tiles_x = (int)((w + tw - 1) / tw);
            j.chunks = j.tiles_x * (int)((h + th - 1) / th);
        } else {
            j.y0 = dw.min.y;
            j.chunks = (int)((h + j.lines - 1) / j.lines);
        }
    }
    channels = chl->num_channels;
    for (i = 0; i < channels; i++)
        unpacked += !skipped(skip, chl->entries[i].name.str);
    pthread_mutex_init(&j.lock, NULL);
    t0 = now();
    for (i = 0; i < threads; i++) {
        if (pthread_create(&tid[i], NULL, worker, &j) != 0)
            break;
        started++;
    }
    if (started == 0)
        worker(&j);
    for (i = 0; i < started; i++)
        pthread_join(tid[i], NULL);
    t1 = now();
    pthread_mutex_destroy(&j.lock);
    exr_finish(&ctx);
    if (j.failed) {
        fprintf(stderr, "polvis-floor-decode: %s: %s\n", path, j.err);
        return 2;
    }
    printf("floor-decode: %s %dx%d, %d channels (%d unpacked), %d chunks, -j%d: %.3f s\n", path,
           (int)(dw.max.x - dw.min.x + 1), (int)(dw.max.y - dw.min.y + 1), channels, unpacked,
           j.chunks, threads, t1 - t0);
    return 0;
}

static int usage(void)
{
    fprintf(stderr, "usage: polvis-floor-decode [-j N] [--part I] [--skip NAME,...] FILE.exr...\n");
    return 1;
}

int main(int argc, char **argv)
{
    int threads = 1, part = 0, i, st = 0, files = 0;
    const char *skip = "";
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "-j", 2) == 0) {
            const char *v = a[2] ? a + 2 : (i + 1 < argc ? argv[++i] : "");
            char *end;
            long n = strtol(v, &end, 10);
            if (!*v || *end || n < 1 || n > FLOOR_MAX_THREADS)
                return usage();
            threads = (int)n;
        } else if (strcmp(a, "--part") == 0 && i + 1 < argc) {
            char *end;
            long n = strtol(argv[++i], &end, 10);
            if (*end || n < 0 || n > 1000000)
                return usage();
            part = (int)n;
        } else if (strcmp(a, "--skip") == 0 && i + 1 < argc) {
            skip = argv[++i];
        } else if (a[0] == '-' && a[1]) {
            return usage();
        }
    }
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "-j", 2) == 0) {
            if (!a[2])
                i++;
            continue;
        }
        if (strcmp(a, "--part") == 0 || strcmp(a, "--skip") == 0) {
            i++;
            continue;
        }
        files++;
        if (decode_file(a, part, threads, skip) != 0)
            st = 2;
    }
    return files ? st : usage();
}
