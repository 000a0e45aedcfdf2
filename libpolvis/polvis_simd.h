/* polvis_simd.h - the vector forms of the per-block kernels and their runtime dispatch. Not installed.
 *
 * Every batch call (polvis_reduce, polvis_shade, polvis_shade_many, polvis_render, the exposure sums)
 * runs one of three forms of the same per-block kernels:
 *   SCALAR  polvis__reduce_block (polvis_weights.c) and polvis__shade_run (polvis_pixel.c): the
 *           reference, one pixel at a time, written as the spec's rules;
 *   SSE2    polvis_kern_sse2.c: 2 pixels per vector (baseline on x86-64);
 *   AVX2    polvis_kern_avx2.c (compiled with -mavx2): 4 pixels per vector, chosen at run time
 *           when the CPU and the OS support AVX2 (__builtin_cpu_supports).
 * Both vector forms are one source, polvis_kern.h (and polvis_filtkern.h for the filter images), included
 * with the vector width as a macro. They evaluate every IEEE binary64 operation of the scalar form, with
 * the same operands in the same order (no fused multiply-add: -ffp-contract=off, and -mavx2 does not
 * enable FMA), so each lane is the scalar result bit for bit. Only sqrt, +, -, *, / and compares are
 * vectorised (all correctly rounded or exact); pow (the encoder's rare slow path) stays a scalar libm
 * call. The one computation that is not the scalar form's is the AVX2 encoder's: a binary32
 * approximation whose floor is the rule's code wherever it is taken (POLVIS__ENC_DELTA below;
 * tests/unit/test_simd_encode.c). tests/unit/test_simd_shade.c and test_simd_reduce.c check each form
 * against the scalar one over millions of random and edge-case pixels.
 * The camera kernel (polvis_camkern.h, polvis_mosaic.h) takes the same choice, through polvis__isa().
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef POLVIS_SIMD_H
#define POLVIS_SIMD_H

#include "polvis_internal.h"

enum { POLVIS__ISA_SCALAR = 0, POLVIS__ISA_SSE2 = 1, POLVIS__ISA_AVX2 = 2, POLVIS__ISA_COUNT = 3 };

/* The form the batch calls use: the forced one (polvis__isa_force), else the best this build and
 * CPU have. */
int polvis__isa(void);

/* 1 when this build has form `isa` and the CPU runs it. */
int polvis__isa_available(int isa);

/* Test and benchmark hook (not in polvis.h): force form `isa` for every later batch call, or -1 for
 * the automatic choice. Returns 0, or -1 (nothing changed) when the form is not available. Not
 * thread-safe: call it while no batch call runs. */
int polvis__isa_force(int isa);

/* Name of a form ("scalar", "sse2", "avx2"). */
const char *polvis__isa_name(int isa);

/* Reduced records of a block as arrays (structure of arrays), padded with zeros to a whole number of
 * vectors: v[k][p] is field k (S0..S3, Y) of pixel p. w[c][p] is channel c of the wheel colour W
 * (spec 21, polvis__wheel_colour) of pixel p for the wheel `wheel`, POLVIS__NO_WHEEL when w is not
 * filled: the vector forms of the AoLP modes read it, the other modes do not. */
typedef struct polvis__soa {
    double v[POLVIS_REDUCED_STRIDE][POLVIS__BLOCK];
    double w[3][POLVIS__BLOCK];
    uint32_t wheel;
} polvis__soa;

#define POLVIS__NO_WHEEL 0xffffffffu

/* n <= POLVIS__BLOCK reduced records into soa (the rest of each array set to 0; w not filled). */
void polvis__soa_load(const double *reduced, size_t n, polvis__soa *soa);

/* Fills soa->w with the colour of wheel `wheel` (checked) of the n pixels loaded (0 after them), unless
 * it holds that wheel already: the outputs of one block that use the same wheel compute it once. The
 * scalar reference; the vector forms (polvis__soa_wheel_sse2/avx2, polvis_wheelkern.h) give the same
 * colours without a libm atan2 for almost every pixel. */
void polvis__soa_wheel(polvis__soa *soa, uint32_t wheel, size_t n);

/* The records polvis__reduce_block would write (n <= POLVIS__BLOCK), straight into soa as
 * polvis__soa_load would hold them (polvis_reduce.h; the scalar form, in polvis_weights.c). */
void polvis__reduce_block_soa(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                              uint32_t y, size_t n, polvis__soa *soa);

/* spec R13 for n values already clamped to [0, 1] (clamp01 applied, no NaN): codes of
 * v[0][p], v[1][p], v[2][p] into rgb[3p], rgb[3p + 1], rgb[3p + 2]. Without branches on the data
 * except the guard-band case, which calls pow as polvis_encode_srgb8 does (polvis_pixel.c). */
void polvis__encode_rgb(double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb);

/* Outputs that polvis__shade_block_x shades together: their F and C are the same because they differ
 * at most in overlay and, outside the raw component form (which scales S_j by it), in exposure
 * (polvis_render.c polvis__same_colour). */
#define POLVIS__SAME 4

/* Per-block kernels of one vector form (x = sse2 or avx2); same contracts as the scalar
 * polvis__reduce_block and polvis__shade_run, except that shade takes the block as a polvis__soa
 * (n <= POLVIS__BLOCK) and shades m <= POLVIS__SAME outputs of the same F and C at once.
 * Declared only where they are built. */
#if defined(__x86_64__) || defined(__i386__)
#define POLVIS__HAVE_X86 1
void polvis__shade_block_sse2(const polvis_render_params *const *params, size_t m,
                              const polvis__soa *soa, size_t n, uint8_t *const *rgb);
/* The clamped linear outputs the shade kernels encode (every mode but SANITY; for the AoLP modes
 * soa->w must hold params->wheel, polvis__soa_wheel): for the tests. */
void polvis__linear_block_sse2(const polvis_render_params *params, const polvis__soa *soa,
                               size_t n, double v[3][POLVIS__BLOCK]);
void polvis__linear_block_avx2(const polvis_render_params *params, const polvis__soa *soa,
                               size_t n, double v[3][POLVIS__BLOCK]);
void polvis__reduce_block_avx2(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                               uint32_t y, size_t n, double *reduced, uint8_t *causes);
void polvis__reduce_block_soa_avx2(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                                   uint32_t y, size_t n, polvis__soa *soa);
void polvis__shade_block_avx2(const polvis_render_params *const *params, size_t m,
                              const polvis__soa *soa, size_t n, uint8_t *const *rgb);
void polvis__encode_block_sse2(double k, double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb);
void polvis__encode_block_avx2(double k, double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb);
/* The AVX2 encoder's approximation of the rule's y = 255 E(f) + 0.5 for 8 binary32 f with
 * 0.0031308 < f <= 1 (polvis_kern.h polvis__k_enc_y8): for the tests. Where it lies at least
 * POLVIS__ENC_DELTA from an integer, the encoder takes its floor as the code; elsewhere it applies the
 * rule. Sound because it never lies POLVIS__ENC_DELTA - 1e-5 or more from the rule's y (of f). */
void polvis__enc_y8_avx2(const float f[8], float y[8]);
/* The vector wheels (polvis_wheelkern.h), and their approximation of atan2 of 2 (sse2) or 4 (avx2)
 * lanes for the tests: at[l], with ok[l] != 0 where it is within 3.4e-11 of the exact angle. */
void polvis__soa_wheel_sse2(polvis__soa *soa, uint32_t wheel, size_t n);
void polvis__soa_wheel_avx2(polvis__soa *soa, uint32_t wheel, size_t n);
void polvis__wheel_atan2_sse2(const double *y, const double *x, double *at, int64_t *ok);
void polvis__wheel_atan2_avx2(const double *y, const double *x, double *at, int64_t *ok);
#define POLVIS__ENC_DELTA 0x1p-10f
#else
#define POLVIS__HAVE_X86 0
#endif

/* Dispatching forms used by polvis_render.c: reduce a block, shade a block (of at most
 * POLVIS__BLOCK records, AoS as polvis_reduce writes them) with the form `isa`. */
void polvis__reduce_block_isa(int isa, const polvis__red *red, const polvis_plane *planes,
                              uint32_t x0, uint32_t y, size_t n, double *reduced, uint8_t *causes);

/* polvis_encode_srgb8(k * v[c][p]) into rgb[3p + c] for n <= POLVIS__BLOCK pixels with the form isa
 * (v is overwritten): the filter images' encoder. */
void polvis__encode_block_isa(int isa, double k, double v[3][POLVIS__BLOCK], size_t n, uint8_t *rgb);

#endif /* POLVIS_SIMD_H */
