/* tool_stream.c - the band scheduler of the tools (see tool_stream.h).
 *
 * One mutex and one condition variable guard all scheduling state; the work itself (decode, reduce,
 * shade, PNG rows) runs unlocked. Every thread loops: first it looks for a sink whose next band is ready,
 * the oldest such band first (consuming frees memory and the window's room; engine_pick_sink), otherwise
 * it claims the next band to decode if the window has room, otherwise it waits. A band's slot is recycled
 * once every sink has consumed it; its decode buffer too, or (ops->planes_in_work) as soon as its work
 * step is done, from a pool of one per thread.
 */
#include "tool_stream.h"

#include "tool_status.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { SLOT_FREE = 0, SLOT_DECODING, SLOT_READY, SLOT_FAILED };

typedef struct stream_slot {
    uint32_t band;
    int state;
    int status;
    char err[512];
    void *buf;
    void *user_slot;
    polvis_plane *planes;
    tool_band info;
} stream_slot;

typedef struct stream_engine {
    pthread_mutex_t mu;
    pthread_cond_t cv;
    const tool_producer *p;
    const tool_stream_ops *ops;
    uint32_t total;
    uint32_t window;
    stream_slot *slots;
    uint32_t next_claim;
    uint32_t *sink_next;
    unsigned char *sink_busy;
    uint32_t min_next;
    unsigned decoding, decoders; /* bands being decoded; the most at once */
    void **pool;                 /* planes_in_work: the free decode buffers (pool_free of them) */
    unsigned pool_free, pool_size;
    int abort;
    int status;
    char err[512];
} stream_engine;

uint32_t tool_stream_window(unsigned threads)
{
    return threads <= 1 ? 1u : threads + 1u;
}

unsigned tool_online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    if (n < 1)
        return 1;
    if (n > 256)
        return 256;
    return (unsigned)n;
}

/* Caller holds the lock. */
static void engine_fail(stream_engine *e, int status, const char *err)
{
    if (!e->abort) {
        e->abort = 1;
        e->status = status ? status : TOOL_EXIT_INTERNAL;
        snprintf(e->err, sizeof e->err, "%s", err);
    }
    pthread_cond_broadcast(&e->cv);
}

/* Caller holds the lock: recompute the slowest sink and release the slots all sinks have passed. */
static void engine_update_min(stream_engine *e)
{
    uint32_t m = e->total;
    size_t s;
    for (s = 0; s < e->ops->sink_count; s++)
        if (e->sink_next[s] < m)
            m = e->sink_next[s];
    while (e->min_next < m) {
        e->slots[e->min_next % e->window].state = SLOT_FREE;
        e->min_next++;
    }
}

/* Caller holds the lock: whether the next band may be claimed for decoding now (the window, the cap on
 * bands decoded at once, a free pooled buffer). */
static int engine_can_decode(const stream_engine *e)
{
    return e->next_claim < e->total && e->next_claim - e->min_next < e->window && e->decoding < e->decoders &&
           (!e->pool || e->pool_free > 0);
}

/* Caller holds the lock: the sink to run next, *s: of the sinks not running whose next band is ready, the
 * one whose band is oldest (the lowest sink first among equals). So a band's sinks are all run before
 * a later band's: it is released (its slot, the window's room for the next decode) as early as can be,
 * and the later bands stay as work for a thread that would otherwise wait for a decode. 1 when found,
 * 0 when none is ready; a band that failed to decode aborts the run (e->abort). */
static int engine_pick_sink(stream_engine *e, size_t *s)
{
    uint32_t best = e->total;
    size_t k;
    for (k = 0; k < e->ops->sink_count; k++) {
        uint32_t b = e->sink_next[k];
        const stream_slot *sl;
        if (e->sink_busy[k] || b >= best)
            continue;
        sl = &e->slots[b % e->window];
        if (sl->band != b)
            continue;
        if (sl->state == SLOT_FAILED) {
            engine_fail(e, sl->status, sl->err);
            return 0;
        }
        if (sl->state == SLOT_READY) {
            best = b;
            *s = k;
        }
    }
    return best < e->total;
}

static void *engine_worker(void *arg)
{
    stream_engine *e = arg;
    const tool_producer *p = e->p;
    const tool_stream_ops *ops = e->ops;
    char err[512];

    pthread_mutex_lock(&e->mu);
    for (;;) {
        size_t s = 0;
        int found = 0;
        if (e->abort)
            break;
        /* 1. a sink whose next band is ready (after a decode that can start now, when decodes come first) */
        if (!(ops->decode_first && engine_can_decode(e)))
            found = engine_pick_sink(e, &s);
        if (e->abort)
            break;
        if (found) {
            uint32_t b = e->sink_next[s];
            stream_slot *sl = &e->slots[b % e->window];
            int rc;
            e->sink_busy[s] = 1;
            pthread_mutex_unlock(&e->mu);
            err[0] = '\0';
            rc = ops->sink(ops->user, s, sl->user_slot, &sl->info, err, sizeof err);
            pthread_mutex_lock(&e->mu);
            e->sink_busy[s] = 0;
            if (rc) {
                engine_fail(e, rc, err);
                break;
            }
            e->sink_next[s]++;
            engine_update_min(e);
            pthread_cond_broadcast(&e->cv);
            continue;
        }
        /* 2. decode the next band if the window allows */
        if (engine_can_decode(e)) {
            uint32_t b = e->next_claim++;
            stream_slot *sl = &e->slots[b % e->window];
            int rc;
            sl->band = b;
            sl->state = SLOT_DECODING;
            e->decoding++;
            if (e->pool)
                sl->buf = e->pool[--e->pool_free];
            pthread_mutex_unlock(&e->mu);
            err[0] = '\0';
            sl->info.index = b;
            sl->info.y0 = b * p->band_rows;
            sl->info.rows = p->height - sl->info.y0 < p->band_rows ? p->height - sl->info.y0 : p->band_rows;
            sl->info.planes = sl->planes;
            memset(sl->planes, 0, p->plane_count * sizeof *sl->planes);
            rc = p->decode(p->ctx, b, sl->buf, sl->planes, err, sizeof err);
            pthread_mutex_lock(&e->mu);
            e->decoding--; /* the next band may be decoded while this one is worked on */
            pthread_cond_broadcast(&e->cv);
            pthread_mutex_unlock(&e->mu);
            if (!rc && ops->work)
                rc = ops->work(ops->user, sl->user_slot, &sl->info, err, sizeof err);
            pthread_mutex_lock(&e->mu);
            if (e->pool) { /* the planes are done with: the buffer serves the next decode */
                e->pool[e->pool_free++] = sl->buf;
                sl->buf = NULL;
                sl->info.planes = NULL;
            }
            if (rc) {
                sl->status = rc;
                snprintf(sl->err, sizeof sl->err, "%s", err);
                sl->state = SLOT_FAILED;
            } else {
                sl->state = SLOT_READY;
            }
            pthread_cond_broadcast(&e->cv);
            continue;
        }
        if (e->min_next >= e->total)
            break;
        pthread_cond_wait(&e->cv, &e->mu);
    }
    pthread_cond_broadcast(&e->cv);
    pthread_mutex_unlock(&e->mu);
    return NULL;
}

/* The slots of the window (their planes, caller's state and, unless pooled, decode buffers) and the pool
 * of decode buffers (ops->planes_in_work: one per thread or ops->buffers, at most one per slot). 0 or -1 (out of memory:
 * engine_free frees what was made). */
static int engine_alloc(stream_engine *e, unsigned threads)
{
    const tool_producer *p = e->p;
    const tool_stream_ops *ops = e->ops;
    uint32_t i, w = e->window;
    if (ops->planes_in_work && ops->work && p->slot_bytes) {
        e->pool_size = ops->buffers && ops->buffers < threads ? ops->buffers : threads;
        if (e->pool_size > w)
            e->pool_size = w;
        e->pool = calloc(e->pool_size, sizeof *e->pool);
        if (!e->pool)
            return -1;
        for (i = 0; i < e->pool_size; i++) {
            if (!(e->pool[i] = malloc(p->slot_bytes)))
                return -1;
            e->pool_free++;
        }
    }
    e->slots = calloc(w, sizeof *e->slots);
    e->sink_next = calloc(ops->sink_count, sizeof *e->sink_next);
    e->sink_busy = calloc(ops->sink_count, 1);
    if (!e->slots || !e->sink_next || !e->sink_busy)
        return -1;
    for (i = 0; i < w; i++) {
        stream_slot *sl = &e->slots[i];
        sl->band = UINT32_MAX;
        sl->planes = calloc(p->plane_count ? p->plane_count : 1, sizeof *sl->planes);
        if (!sl->planes)
            return -1;
        if (p->slot_bytes && !e->pool && !(sl->buf = malloc(p->slot_bytes)))
            return -1;
        if (ops->slot_new && !(sl->user_slot = ops->slot_new(ops->user)))
            return -1;
    }
    return 0;
}

static void engine_free(stream_engine *e)
{
    uint32_t i;
    for (i = 0; e->slots && i < e->window; i++) {
        free(e->slots[i].planes);
        free(e->slots[i].buf);
        if (e->slots[i].user_slot && e->ops->slot_free)
            e->ops->slot_free(e->ops->user, e->slots[i].user_slot);
    }
    free(e->slots);
    for (i = 0; i < e->pool_free; i++)
        free(e->pool[i]);
    free(e->pool);
    free(e->sink_next);
    free(e->sink_busy);
}

int tool_stream_run(const tool_producer *producer, const tool_stream_ops *ops, unsigned threads,
                    char *err, size_t err_size)
{
    stream_engine e;
    pthread_t *tids = NULL;
    unsigned started = 0, i;
    uint32_t w;
    int status = 0;

    if (err_size)
        err[0] = '\0';
    if (producer->band_rows == 0 || ops->sink_count == 0 || !ops->sink) {
        snprintf(err, err_size, "internal error: bad stream parameters");
        return TOOL_EXIT_INTERNAL;
    }
    if (producer->width == 0 || producer->height == 0)
        return 0;
    memset(&e, 0, sizeof e);
    e.p = producer;
    e.ops = ops;
    e.total = (uint32_t)(((uint64_t)producer->height + producer->band_rows - 1) / producer->band_rows);
    if (threads < 1)
        threads = 1;
    w = tool_stream_window(threads);
    if (w > e.total)
        w = e.total;
    e.window = w;
    e.decoders = ops->decoders && ops->decoders < threads ? ops->decoders : threads;
    if (engine_alloc(&e, threads) != 0)
        goto oom;
    if (pthread_mutex_init(&e.mu, NULL) != 0) {
        snprintf(err, err_size, "cannot create a mutex");
        status = TOOL_EXIT_INTERNAL;
        goto done;
    }
    if (pthread_cond_init(&e.cv, NULL) != 0) {
        pthread_mutex_destroy(&e.mu);
        snprintf(err, err_size, "cannot create a condition variable");
        status = TOOL_EXIT_INTERNAL;
        goto done;
    }
    if (threads > 1 && w > 1) {
        tids = calloc(threads - 1, sizeof *tids);
        if (tids)
            for (i = 0; i + 1 < threads; i++) {
                if (pthread_create(&tids[i], NULL, engine_worker, &e) != 0)
                    break; /* run with the threads we have */
                started++;
            }
    }
    engine_worker(&e);
    for (i = 0; i < started; i++)
        pthread_join(tids[i], NULL);
    free(tids);
    pthread_cond_destroy(&e.cv);
    pthread_mutex_destroy(&e.mu);
    if (e.abort) {
        status = e.status;
        snprintf(err, err_size, "%s", e.err);
    }
    goto done;
oom:
    snprintf(err, err_size, "out of memory");
    status = TOOL_EXIT_INTERNAL;
done:
    engine_free(&e);
    return status;
}
