/* cli_png.c - PNG writing for polvis-c (see cli_png.h); the files themselves come from tool_output. */
#include "cli_png.h"

#include "tool_status.h"

#include <errno.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>
#include <zlib.h>

/* ---- Band-parallel deflate (see cli_png.h) ------------------------------------------------------ */

/* A job: `rows` image rows starting at row y0, preceded by `ctx_rows` rows of context (the previous
 * row for the filter of row y0, and enough rows for a 32 KiB deflate dictionary). */
typedef struct png_job {
    struct png_job *qnext;  /* global queue */
    struct png_job *onext;  /* this writer's pending list */
    uint8_t *raw;           /* (ctx_rows + rows) * rowbytes */
    uint32_t ctx_rows, rows, y0;
    int last;
    int level;
    size_t rowbytes;
    uint8_t *filt;          /* (ctx_rows + rows) * (rowbytes + 1) */
    uint8_t *out;
    size_t out_cap, out_len, filt_len;
    uLong adler;
    int state;              /* 0 queued, 1 running, 2 done */
    int failed;
} png_job;

static struct {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    png_job *head, *tail;
    unsigned want, started;
    pthread_t tids[64];
    int stop, atexit_done;
} pool = {PTHREAD_MUTEX_INITIALIZER, PTHREAD_COND_INITIALIZER, NULL, NULL, 1, 0, {0}, 0, 0};

static int png_level = CLI_PNG_LEVEL_DEFAULT;
static unsigned open_writers; /* PNGs being written (under pool.mu) */

void cli_png_set_threads(unsigned threads)
{
    pool.want = threads < 1 ? 1 : threads > 64 ? 64 : threads;
}

void cli_png_set_level(int level)
{
    png_level = level;
}

/* The Paeth predictor, written as selects (no branch on the data). */
static unsigned char paeth(int a, int b, int c)
{
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    int bc = pb <= pc ? b : c;
    return (unsigned char)(pa <= pb && pa <= pc ? a : bc);
}

/* PNG filter of one row (3 bytes per pixel): filter type t into dst[0], bytes into dst[1..n]. */
static void filter_row(int t, const uint8_t *row, const uint8_t *prev, size_t n, uint8_t *dst)
{
    size_t i;
    dst[0] = (uint8_t)t;
    dst++;
    switch (t) {
    case 0: memcpy(dst, row, n); break;
    case 1:
        for (i = 0; i < n; i++)
            dst[i] = (uint8_t)(row[i] - (i >= 3 ? row[i - 3] : 0));
        break;
    case 2:
        for (i = 0; i < n; i++)
            dst[i] = (uint8_t)(row[i] - prev[i]);
        break;
    case 3:
        for (i = 0; i < n; i++)
            dst[i] = (uint8_t)(row[i] - (((i >= 3 ? row[i - 3] : 0) + prev[i]) >> 1));
        break;
    default:
        for (i = 0; i < n; i++)
            dst[i] = (uint8_t)(row[i] - (i >= 3 ? paeth(row[i - 3], prev[i], prev[i - 3]) : paeth(0, prev[i], 0)));
        break;
    }
}

/* |v as a signed byte|, without a branch: v < 128 ? v : 256 - v. */
static unsigned sad(unsigned v)
{
    unsigned m = v >> 7;
    return (v ^ (0u - m)) + m + (m << 8); /* v >= 128: ~v + 1 + 256 = 256 - v (mod 2^32) */
}

/* libpng's heuristic: the filter with the least sum of |signed byte| (the first of equal sums). It
 * depends only on the row and the previous row, so the filtered stream does not depend on how the image
 * is cut into jobs. The five sums are exact, so they are made in one pass over the row. */
static void filter_adaptive(const uint8_t *row, const uint8_t *prev, size_t n, uint8_t *dst, uint8_t *tmp)
{
    unsigned long sum[5] = {0, 0, 0, 0, 0}, best_sum = (unsigned long)-1;
    unsigned long s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0;
    size_t i;
    int t, best = 0;
    (void)tmp;
    for (i = 0; i < 3 && i < n; i++) { /* no left neighbour: a = c = 0 */
        unsigned r = row[i], b = prev[i];
        s0 += sad(r);
        s1 += sad(r);
        s2 += sad((r - b) & 0xffu);
        s3 += sad((r - (b >> 1)) & 0xffu);
        s4 += sad((r - b) & 0xffu);
    }
    for (; i < n; i++) {
        unsigned r = row[i], a = row[i - 3], b = prev[i], c = prev[i - 3];
        s0 += sad(r);
        s1 += sad((r - a) & 0xffu);
        s2 += sad((r - b) & 0xffu);
        s3 += sad((r - ((a + b) >> 1)) & 0xffu);
        s4 += sad((r - paeth((int)a, (int)b, (int)c)) & 0xffu);
    }
    sum[0] = s0, sum[1] = s1, sum[2] = s2, sum[3] = s3, sum[4] = s4;
    for (t = 0; t < 5; t++)
        if (sum[t] < best_sum) {
            best_sum = sum[t];
            best = t;
        }
    filter_row(best, row, prev, n, dst);
}

static void job_run(png_job *j)
{
    size_t n = j->rowbytes, total = (size_t)j->ctx_rows + j->rows, r, ctx_len, dict_len;
    /* raw row 0 is image row y0 - ctx_rows; filtered unless it only serves as the previous row */
    size_t first = j->y0 == j->ctx_rows ? 0 : 1;
    uint8_t *tmp = malloc(n + 1), *zrow = calloc(n ? n : 1, 1);
    z_stream zs;
    int zr;

    if (!tmp || !zrow) {
        free(tmp);
        free(zrow);
        j->failed = 1;
        return;
    }
    for (r = first; r < total; r++)
        filter_adaptive(j->raw + r * n, r == 0 ? zrow : j->raw + (r - 1) * n, n, j->filt + r * (n + 1), tmp);
    free(tmp);
    free(zrow);
    free(j->raw); /* filtered (the next job's context was copied at submit): a waiting job keeps only out */
    j->raw = NULL;
    memset(&zs, 0, sizeof zs);
    if (deflateInit2(&zs, j->level, Z_DEFLATED, -15, 8, Z_FILTERED) != Z_OK) {
        j->failed = 1;
        return;
    }
    ctx_len = (j->ctx_rows - first) * (n + 1);
    if (j->ctx_rows == 0)
        ctx_len = 0;
    dict_len = ctx_len < 32768 ? ctx_len : 32768;
    if (dict_len && deflateSetDictionary(&zs, j->filt + first * (n + 1) + ctx_len - dict_len, (uInt)dict_len) != Z_OK) {
        deflateEnd(&zs);
        j->failed = 1;
        return;
    }
    j->filt_len = (size_t)j->rows * (n + 1);
    j->out_cap = deflateBound(&zs, (uLong)j->filt_len) + 64;
    j->out = malloc(j->out_cap);
    if (!j->out) {
        deflateEnd(&zs);
        j->failed = 1;
        return;
    }
    zs.next_in = j->filt + (size_t)j->ctx_rows * (n + 1);
    zs.avail_in = (uInt)j->filt_len;
    zs.next_out = j->out;
    zs.avail_out = (uInt)j->out_cap;
    zr = deflate(&zs, j->last ? Z_FINISH : Z_FULL_FLUSH);
    if ((j->last && zr != Z_STREAM_END) || (!j->last && zr != Z_OK) || zs.avail_in != 0) {
        deflateEnd(&zs);
        j->failed = 1;
        return;
    }
    j->out_len = j->out_cap - zs.avail_out;
    deflateEnd(&zs);
    j->adler = adler32(1L, j->filt + (size_t)j->ctx_rows * (n + 1), (uInt)j->filt_len);
    free(j->filt);
    j->filt = NULL;
}

/* Takes j off the queue (pool.mu held); 0 when it is not there (a worker has it already). */
static int queue_take(png_job *j)
{
    png_job **pp = &pool.head, *prev = NULL;
    while (*pp && *pp != j) {
        prev = *pp;
        pp = &(*pp)->qnext;
    }
    if (*pp != j)
        return 0;
    *pp = j->qnext;
    if (pool.tail == j)
        pool.tail = prev;
    return 1;
}

/* Runs a job taken off the queue: pool.mu held on entry and on return, released while it runs; the
 * job's state goes 1 (running) then 2 (done), and its waiter is woken. */
static void job_run_taken(png_job *j)
{
    j->state = 1;
    pthread_mutex_unlock(&pool.mu);
    job_run(j);
    pthread_mutex_lock(&pool.mu);
    j->state = 2;
    pthread_cond_broadcast(&pool.cv);
}

static void *pool_worker(void *arg)
{
    (void)arg;
    pthread_mutex_lock(&pool.mu);
    for (;;) {
        png_job *j;
        while (!pool.head && !pool.stop)
            pthread_cond_wait(&pool.cv, &pool.mu);
        if (!pool.head)
            break;
        j = pool.head;
        queue_take(j);
        job_run_taken(j);
    }
    pthread_mutex_unlock(&pool.mu);
    return NULL;
}

static void pool_shutdown(void)
{
    unsigned i, n;
    pthread_mutex_lock(&pool.mu);
    pool.stop = 1;
    n = pool.started;
    pthread_cond_broadcast(&pool.cv);
    pthread_mutex_unlock(&pool.mu);
    for (i = 0; i < n; i++)
        pthread_join(pool.tids[i], NULL);
    pool.started = 0;
}

/* Queues a job (or runs it at once with one thread). Called with pool.mu not held. */
static void pool_submit(png_job *j)
{
    if (pool.want <= 1) {
        job_run(j);
        j->state = 2;
        return;
    }
    pthread_mutex_lock(&pool.mu);
    while (pool.started < pool.want && !pool.stop) {
        if (pthread_create(&pool.tids[pool.started], NULL, pool_worker, NULL) != 0)
            break;
        pool.started++;
        if (!pool.atexit_done) {
            pool.atexit_done = 1;
            atexit(pool_shutdown);
        }
    }
    if (pool.started == 0) {
        pthread_mutex_unlock(&pool.mu);
        job_run(j);
        j->state = 2;
        return;
    }
    j->qnext = NULL;
    if (pool.tail)
        pool.tail->qnext = j;
    else
        pool.head = j;
    pool.tail = j;
    pthread_cond_broadcast(&pool.cv);
    pthread_mutex_unlock(&pool.mu);
}

/* Waits for a job; runs it here when no worker has taken it yet. */
static void pool_wait(png_job *j)
{
    /* j->state is written by the workers under pool.mu: read it under the mutex too (make tsan) */
    pthread_mutex_lock(&pool.mu);
    if (j->state == 0 && queue_take(j))
        job_run_taken(j);
    while (j->state != 2)
        pthread_cond_wait(&pool.cv, &pool.mu);
    pthread_mutex_unlock(&pool.mu);
}

static void job_free(png_job *j)
{
    if (!j)
        return;
    free(j->raw);
    free(j->filt);
    free(j->out);
    free(j);
}

/* ---- PNG --------------------------------------------------------------------------------------- */

struct cli_png {
    png_structp png;
    png_infop info;
    FILE *fp;
    int write_errno;
    uint32_t height, rows_done;
    char msg[200];
    /* IDAT by jobs */
    size_t rowbytes;
    uint32_t job_rows, ctx_max;   /* rows per job; context rows kept for the next job */
    png_job *cur;                 /* filling */
    png_job *pend_head, *pend_tail;
    unsigned pending;
    uint8_t *tail;                /* the last ctx_max rows given */
    uint32_t tail_rows;
    uLong adler;
    int idat_started;
};

static void png_error_cb(png_structp png, png_const_charp msg)
{
    cli_png *w = png_get_error_ptr(png);
    if (w)
        snprintf(w->msg, sizeof w->msg, "%s", msg ? msg : "libpng error");
    png_longjmp(png, 1);
}

static void png_warning_cb(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static void png_write_cb(png_structp png, png_bytep data, png_size_t len)
{
    cli_png *w = png_get_io_ptr(png);
    if (fwrite(data, 1, len, w->fp) != len) {
        w->write_errno = errno ? errno : EIO;
        png_error(png, "write error");
    }
}

static void png_flush_cb(png_structp png)
{
    (void)png;
}

static int png_fail(cli_png *w, char *err, size_t err_size)
{
    if (w->write_errno) {
        snprintf(err, err_size, "write error: %s", strerror(w->write_errno));
        return TOOL_EXIT_OUTPUT;
    }
    snprintf(err, err_size, "PNG encoding failed: %s", w->msg[0] ? w->msg : "libpng error");
    return TOOL_EXIT_INTERNAL;
}

/* ---- IDAT and IEND, written here (libpng writes the signature and the chunks before IDAT) ------- */

void cli_png_job_geometry(uint32_t width, size_t *rowbytes, uint32_t *job_rows, uint32_t *ctx_max)
{
    size_t target = CLI_PNG_JOB_BYTES;
    *rowbytes = (size_t)width * 3;
    *job_rows = (uint32_t)(*rowbytes >= target ? 1 : target / (*rowbytes ? *rowbytes : 1));
    *ctx_max = (uint32_t)((32768 + *rowbytes) / (*rowbytes + 1)) + 1;
}

static int idat_setup(cli_png *w, uint32_t width, char *err, size_t err_size)
{
    cli_png_job_geometry(width, &w->rowbytes, &w->job_rows, &w->ctx_max);
    w->tail = malloc((size_t)w->ctx_max * (w->rowbytes ? w->rowbytes : 1));
    w->adler = 1L;
    if (!w->tail) {
        snprintf(err, err_size, "out of memory");
        return TOOL_EXIT_INTERNAL;
    }
    return 0;
}

static int put(cli_png *w, const void *p, size_t n, uLong *crc)
{
    if (crc)
        *crc = crc32(*crc, p, (uInt)n);
    if (n && fwrite(p, 1, n, w->fp) != n) {
        w->write_errno = errno ? errno : EIO;
        return -1;
    }
    return 0;
}

static int put_u32(cli_png *w, uint32_t v, uLong *crc)
{
    uint8_t b[4];
    b[0] = (uint8_t)(v >> 24);
    b[1] = (uint8_t)(v >> 16);
    b[2] = (uint8_t)(v >> 8);
    b[3] = (uint8_t)v;
    return put(w, b, 4, crc);
}

static int write_fail(cli_png *w, char *err, size_t err_size)
{
    snprintf(err, err_size, "write error: %s", strerror(w->write_errno ? w->write_errno : EIO));
    return TOOL_EXIT_OUTPUT;
}

/* Writes the oldest pending job as one IDAT chunk: the zlib header before the first job's deflate
 * data, the combined Adler-32 after the last one's. */
static int idat_write_oldest(cli_png *w, char *err, size_t err_size)
{
    png_job *j = w->pend_head;
    uint8_t hdr[2];
    uLong crc = crc32(0L, Z_NULL, 0);
    size_t len;
    int st = 0;

    pool_wait(j);
    w->pend_head = j->onext;
    if (!w->pend_head)
        w->pend_tail = NULL;
    w->pending--;
    if (j->failed) {
        job_free(j);
        snprintf(err, err_size, "PNG encoding failed: out of memory or zlib error");
        return TOOL_EXIT_INTERNAL;
    }
    w->adler = adler32_combine(w->adler, j->adler, (z_off_t)j->filt_len);
    len = j->out_len + (w->idat_started ? 0 : 2) + (j->last ? 4 : 0);
    if (put_u32(w, (uint32_t)len, NULL) || put(w, "IDAT", 4, &crc))
        st = -1;
    if (!st && !w->idat_started) {
        /* CMF: deflate, 32 KiB window; FLG: FLEVEL as zlib sets it, FCHECK */
        int lv = j->level, fl = lv < 2 ? 0 : lv < 6 ? 1 : lv == 6 ? 2 : 3;
        unsigned v;
        hdr[0] = 0x78;
        v = (0x78u << 8) | ((unsigned)fl << 6);
        v += 31 - v % 31;
        hdr[1] = (uint8_t)(v & 0xff);
        st = put(w, hdr, 2, &crc);
        w->idat_started = 1;
    }
    if (!st)
        st = put(w, j->out, j->out_len, &crc);
    if (!st && j->last)
        st = put_u32(w, (uint32_t)w->adler, &crc);
    if (!st)
        st = put_u32(w, (uint32_t)crc, NULL);
    job_free(j);
    return st ? write_fail(w, err, err_size) : 0;
}

/* Hands the filling job to the pool and writes what the window no longer holds. */
static int idat_submit(cli_png *w, char *err, size_t err_size)
{
    png_job *j = w->cur;
    unsigned limit = 0, writers;
    /* Jobs of this PNG in flight: with at least as many PNGs open as threads (--all), they already keep
     * the threads busy, so one job each bounds the memory; otherwise one job per thread. */
    pthread_mutex_lock(&pool.mu);
    writers = open_writers;
    pthread_mutex_unlock(&pool.mu);
    if (pool.want > 1)
        limit = writers >= pool.want ? 1 : pool.want;
    uint32_t keep;
    w->cur = NULL;
    j->last = w->rows_done == w->height;
    j->filt = malloc(((size_t)j->ctx_rows + j->rows) * (w->rowbytes + 1));
    if (!j->filt) {
        job_free(j);
        snprintf(err, err_size, "out of memory");
        return TOOL_EXIT_INTERNAL;
    }
    /* the context of the next job: the last ctx_max rows of this one */
    keep = j->ctx_rows + j->rows < w->ctx_max ? j->ctx_rows + j->rows : w->ctx_max;
    memcpy(w->tail, j->raw + ((size_t)j->ctx_rows + j->rows - keep) * w->rowbytes, (size_t)keep * w->rowbytes);
    w->tail_rows = keep;
    j->onext = NULL;
    if (w->pend_tail)
        w->pend_tail->onext = j;
    else
        w->pend_head = j;
    w->pend_tail = j;
    w->pending++;
    pool_submit(j);
    while (w->pending > limit) {
        int st = idat_write_oldest(w, err, err_size);
        if (st)
            return st;
    }
    return 0;
}

static int idat_rows(cli_png *w, const uint8_t *rgb, ptrdiff_t stride, uint32_t rows, char *err,
                     size_t err_size)
{
    uint32_t r;
    for (r = 0; r < rows; r++) {
        png_job *j = w->cur;
        if (!j) {
            j = calloc(1, sizeof *j);
            if (j) {
                j->y0 = w->rows_done;
                j->ctx_rows = w->tail_rows;
                j->rowbytes = w->rowbytes;
                j->level = png_level;
                j->raw = malloc(((size_t)j->ctx_rows + w->job_rows) * (w->rowbytes ? w->rowbytes : 1));
            }
            if (!j || !j->raw) {
                job_free(j);
                snprintf(err, err_size, "out of memory");
                return TOOL_EXIT_INTERNAL;
            }
            memcpy(j->raw, w->tail, (size_t)j->ctx_rows * w->rowbytes);
            w->cur = j;
        }
        memcpy(j->raw + ((size_t)j->ctx_rows + j->rows) * w->rowbytes, rgb + (ptrdiff_t)r * stride, w->rowbytes);
        j->rows++;
        w->rows_done++;
        if (j->rows == w->job_rows || w->rows_done == w->height) {
            int st = idat_submit(w, err, err_size);
            if (st)
                return st;
        }
    }
    return 0;
}

static int idat_end(cli_png *w, char *err, size_t err_size)
{
    uLong crc = crc32(0L, Z_NULL, 0);
    while (w->pending) {
        int st = idat_write_oldest(w, err, err_size);
        if (st)
            return st;
    }
    if (put_u32(w, 0, NULL) || put(w, "IEND", 4, &crc) || put_u32(w, (uint32_t)crc, NULL))
        return write_fail(w, err, err_size);
    return 0;
}

static int png_begin_inner(cli_png *w, uint32_t width, uint32_t height, png_text *t, size_t text_count,
                           char *err, size_t err_size)
{
    if (setjmp(png_jmpbuf(w->png)))
        return png_fail(w, err, err_size);
    png_set_write_fn(w->png, w, png_write_cb, png_flush_cb);
    png_set_IHDR(w->png, w->info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    /* sRGB intent 0 plus the matching gAMA (45455) and cHRM (sRGB primaries, D65) chunks */
    png_set_sRGB_gAMA_and_cHRM(w->png, w->info, PNG_sRGB_INTENT_PERCEPTUAL);
    png_set_compression_level(w->png, 6);
    if (text_count)
        png_set_text(w->png, w->info, t, (int)text_count);
    png_write_info(w->png, w->info);
    return idat_setup(w, width, err, err_size);
}

int cli_png_begin(cli_png **out, FILE *fp, uint32_t width, uint32_t height, const cli_png_text *text,
                  size_t text_count, char *err, size_t err_size)
{
    cli_png *w;
    png_text *t = NULL;
    size_t i;
    int st;

    *out = NULL;
    w = calloc(1, sizeof *w);
    if (text_count)
        t = calloc(text_count, sizeof *t);
    if (!w || (text_count && !t)) {
        free(w);
        free(t);
        snprintf(err, err_size, "out of memory");
        return TOOL_EXIT_INTERNAL;
    }
    w->fp = fp;
    w->height = height;
    pthread_mutex_lock(&pool.mu);
    open_writers++;
    pthread_mutex_unlock(&pool.mu);
    w->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, w, png_error_cb, png_warning_cb);
    if (w->png)
        w->info = png_create_info_struct(w->png);
    if (!w->png || !w->info) {
        cli_png_destroy(w);
        free(t);
        snprintf(err, err_size, "out of memory");
        return TOOL_EXIT_INTERNAL;
    }
    for (i = 0; i < text_count; i++) {
        t[i].compression = PNG_TEXT_COMPRESSION_NONE;
        t[i].key = (png_charp)text[i].key;
        t[i].text = (png_charp)text[i].value;
        t[i].text_length = strlen(text[i].value);
    }
    st = png_begin_inner(w, width, height, t, text_count, err, err_size);
    free(t);
    if (st) {
        cli_png_destroy(w);
        return st;
    }
    *out = w;
    return 0;
}

int cli_png_rows(cli_png *w, const uint8_t *rgb, ptrdiff_t stride, uint32_t rows, char *err,
                 size_t err_size)
{
    if (rows > w->height - w->rows_done) {
        snprintf(err, err_size, "internal error: more PNG rows than the image height");
        return TOOL_EXIT_INTERNAL;
    }
    return idat_rows(w, rgb, stride, rows, err, err_size);
}

int cli_png_end(cli_png *w, char *err, size_t err_size)
{
    if (w->rows_done != w->height) {
        snprintf(err, err_size, "internal error: %u of %u PNG rows written", (unsigned)w->rows_done,
                 (unsigned)w->height);
        return TOOL_EXIT_INTERNAL;
    }
    return idat_end(w, err, err_size);
}

void cli_png_destroy(cli_png *w)
{
    if (!w)
        return;
    if (w->png)
        png_destroy_write_struct(&w->png, w->info ? &w->info : NULL);
    while (w->pend_head) {
        png_job *j = w->pend_head;
        pool_wait(j);
        w->pend_head = j->onext;
        job_free(j);
    }
    job_free(w->cur);
    free(w->tail);
    pthread_mutex_lock(&pool.mu);
    open_writers--;
    pthread_mutex_unlock(&pool.mu);
    free(w);
}

int cli_png_write_file(const char *path, const uint8_t *rgb, uint32_t width, uint32_t height,
                       const cli_png_text *text, size_t text_count, char *err, size_t err_size)
{
    tool_output out;
    cli_png *png = NULL;
    int st = tool_output_open(&out, path, err, err_size);
    if (st)
        return st;
    st = cli_png_begin(&png, out.fp, width, height, text, text_count, err, err_size);
    if (!st)
        st = cli_png_rows(png, rgb, (ptrdiff_t)width * 3, height, err, err_size);
    if (!st)
        st = cli_png_end(png, err, err_size);
    cli_png_destroy(png);
    if (!st)
        return tool_output_commit(&out, err, err_size);
    tool_output_abort(&out);
    return st;
}

void cli_png_version(char *buf, size_t size)
{
    snprintf(buf, size, "libpng %s", png_get_libpng_ver(NULL));
}
