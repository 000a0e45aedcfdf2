/* tool_stream.h - the band scheduler of the tools (tools/stream): a producer decodes bands, the
 * caller's work step and sinks (the callbacks of tool_stream_ops: polvis-c's renders, plots and maps)
 * consume them. The scheduler knows nothing of what they do.
 *
 * An image is processed as horizontal bands (one EXR chunk, one row of tiles, or a fixed number of rows
 * of an in-memory image). A pool of threads decodes bands ahead (at most `window` bands in flight), runs a
 * per-band `work` step (reduce + shade) right after decoding, and hands each band to every sink. Each
 * sink sees the bands strictly in order 0, 1, 2, ... (one thread at a time), different sinks may run in
 * parallel. So memory is O(width * band_rows * window), independent of the image height, and anything a
 * sink accumulates (PNG rows, exposure sums, statistics) is deterministic whatever the thread count.
 */
#ifndef TOOL_STREAM_H
#define TOOL_STREAM_H
#include <stddef.h>
#include <stdint.h>
#include "polvis.h"

/* Callbacks return 0 on success or a tool exit status (tool_status.h: 2 input, 4 output, 5 internal) and then
 * write a one-line cause (without the file name) into err. */
typedef struct tool_producer {
    uint32_t width, height;
    uint32_t band_rows;   /* band b covers rows [b * band_rows, min(height, (b + 1) * band_rows)) */
    size_t plane_count;   /* planes per band (indexed like the layout's channel names) */
    size_t slot_bytes;    /* bytes of decode buffer per in-flight band (0: none) */
    /* Fills planes for band b; buf holds slot_bytes bytes (NULL when 0). Called from any thread. */
    int (*decode)(void *ctx, uint32_t band, void *buf, polvis_plane *planes, char *err, size_t err_size);
    void *ctx;
} tool_producer;

typedef struct tool_band {
    uint32_t index;  /* band number */
    uint32_t y0;     /* first row (0 = top of the data window) */
    uint32_t rows;
    const polvis_plane *planes;
} tool_band;

typedef struct tool_stream_ops {
    void *user;
    size_t sink_count;
    /* Per in-flight band state owned by the caller (NULL slot_new: none). slot_new returns NULL when out
     * of memory. */
    void *(*slot_new)(void *user);
    void (*slot_free)(void *user, void *slot);
    /* Runs right after decoding, on the decoding thread (may be NULL). */
    int (*work)(void *user, void *slot, const tool_band *band, char *err, size_t err_size);
    /* Sink s consumes the bands in order. */
    int (*sink)(void *user, size_t s, void *slot, const tool_band *band, char *err, size_t err_size);
    /* 1: only the work step reads a band's planes (the sinks see band->planes NULL), so a decode buffer
     * serves the next band as soon as the work step is done: there are as many decode buffers as threads
     * (at most), not one per band in flight. */
    int planes_in_work;
    /* planes_in_work, > 0: at most this many decode buffers, so at most this many bands decoded or in
     * their work step at once (a light work step: one band at a time may keep up); 0: one per thread. */
    unsigned buffers;
    /* > 0: at most this many bands decoded at once, whatever the thread count (the other threads run the
     * work step and the sinks); 0: as many as threads. A decoding thread may hold large buffers (the
     * OpenEXR reader's, per thread that decodes). */
    unsigned decoders;
    /* 1: a thread starts a decode that may start (window, decoders, buffers) before it runs a sink, so that
     * with few decode buffers the next band decodes while the other threads run this band's sinks;
     * 0: ready sinks first. */
    int decode_first;
} tool_stream_ops;

/* Runs the whole image through the sinks with `threads` threads (>= 1; the calling thread is one of them).
 * Returns 0 or the exit status of the first failure in band order (decode errors) or the first sink
 * failure; err receives its cause. */
int tool_stream_run(const tool_producer *producer, const tool_stream_ops *ops, unsigned threads,
                    char *err, size_t err_size);

/* The bands in flight with `threads` threads (before the cap at the band count): threads + 1, i.e. one
 * band per thread being decoded and one being consumed by the sinks; 1 with one thread (which decodes a
 * band only when the sinks are done with the last). Each band holds a decode buffer and what the work
 * step made of it (polvis-c: reduced pixels, plot rows), so this is most of polvis-c's memory. */
uint32_t tool_stream_window(unsigned threads);

/* Number of online processors (>= 1). */
unsigned tool_online_cpus(void);

#endif
