/* tool_exr_direct.h - OpenEXRCore's compressed scan-line chunks decompressed straight into the caller's
 * buffer, in the unpacked layout (one row of each channel after the other, native byte order), with
 * no copy: when that applies, and how a decode pipeline runs so. The reader (tool_exr_bands.c) and the
 * decode floor (bench/floor/floor_decode.c) use it, so that both decode alike. Needs only OpenEXRCore. */
#ifndef TOOL_EXR_DIRECT_H
#define TOOL_EXR_DIRECT_H
#include <stddef.h>

#include <openexr.h>

/* Whether a part's chunks can be decompressed straight into a band buffer: scan lines, compressed by a
 * method whose unpacked bytes are the samples (not B44/B44A, which pack blocks), no channel subsampled
 * (subsampled != 0: some channel's x or y sampling is not 1), on a little-endian host (the file's
 * byte order). */
int tool_exr_direct_ok(int tiled, exr_compression_t compression, int subsampled);

/* Runs pipeline d with its decompressor writing into buf (size bytes) instead of its own unpacked
 * buffer, which is set aside for the run and given back after it (OpenEXRCore keeps a buffer whose
 * recorded size is large enough; it never frees this one); nothing is unpacked or converted. */
exr_result_t tool_exr_run_into(exr_const_context_t ctx, int part, exr_decode_pipeline_t *d, void *buf,
                               size_t size);

#endif
