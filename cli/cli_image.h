/* cli_image.h - a planar float image held in memory (the demo scene, legends). Internal to cli/. */
#ifndef CLI_IMAGE_H
#define CLI_IMAGE_H
#include <stddef.h>
#include <stdint.h>

typedef struct cli_image {
    uint32_t width, height;
    uint32_t channel_count;
    char **names;   /* channel_count malloc'd names, e.g. "S0.R" */
    float **data;   /* channel_count malloc'd planes of width*height floats, row 0 = top */
} cli_image;

/* Frees names and planes and zeroes *img. NULL is a no-op. (Defined in cli_demo.c.) */
void cli_image_free(cli_image *img);

/* demo_exr.c: the OpenEXR outputs of --demo-exr and --write-stokes (camera.c). */
/* Before anything is computed: an existing path must be a regular file (else TOOL_EXIT_OUTPUT) and none
 * of inputs[0..input_count) (else TOOL_EXIT_INPUT). 0, or the status after the message naming path. */
int cli_exr_output_check(const char *path, const char *const *inputs, size_t input_count);
/* Writes img as a one-part scanline OpenEXR file (float channels, ZIP; `comments` unless NULL) through
 * tool_exr_write (temporary file + rename). 0, or the status after the message naming path. */
int cli_image_write_exr(const char *path, const cli_image *img, const char *comments);

#endif
