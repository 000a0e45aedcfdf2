/* tool_exr_direct.c - the direct decompression of scan-line chunks into the caller's buffer
 * (tool_exr_direct.h). */
#include "tool_exr_direct.h"

#include <stdint.h>
#include <string.h>

int tool_exr_direct_ok(int tiled, exr_compression_t compression, int subsampled)
{
    const uint16_t one = 1;
    unsigned char lsb;
    memcpy(&lsb, &one, 1);
    return !tiled && lsb && !subsampled && compression != EXR_COMPRESSION_NONE
           && compression != EXR_COMPRESSION_B44 && compression != EXR_COMPRESSION_B44A;
}

exr_result_t tool_exr_run_into(exr_const_context_t ctx, int part, exr_decode_pipeline_t *d, void *buf,
                               size_t size)
{
    void *own = d->unpacked_buffer;
    size_t own_size = d->unpacked_alloc_size;
    exr_result_t rv;
    d->unpacked_buffer = buf;
    d->unpacked_alloc_size = size;
    d->unpack_and_convert_fn = NULL; /* the planes point into buf */
    rv = exr_decoding_run(ctx, part, d);
    d->unpacked_buffer = own;
    d->unpacked_alloc_size = own_size;
    return rv;
}
