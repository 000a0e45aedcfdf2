/* polvis_internal.h - private declarations shared by the libpolvis sources. Not installed.
 *
 * Spec sections: 2.3 (half samples: polvis__half_to_double), 2.4 (binary64 arithmetic, no FMA: the
 * FLT_EVAL_METHOD guard below). The sanity test of spec 10 (R12) is in polvis_sanity.h.
 *
 * Internal functions that cross files are named polvis__*; with -fvisibility=hidden they are not
 * exported from the shared library (the unit tests may reach them by linking the static archive).
 *
 * SPDX-License-Identifier: MIT
 */
#ifndef POLVIS_INTERNAL_H
#define POLVIS_INTERNAL_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "polvis.h"

/* The spec fixes every result to the last bit of IEEE binary64 arithmetic (spec 2.4): no excess
 * precision and no fused multiply-add. The Makefile passes -ffp-contract=off; clang also honours the
 * standard pragma (GCC does not implement it and would warn). */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD > 0
#error "libpolvis needs binary64 evaluation (FLT_EVAL_METHOD 0); on x86-32 build with -msse2 -mfpmath=sse"
#endif
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

/* Pixels processed per block by the batch calls (stack buffers, no allocation). */
#define POLVIS__BLOCK 64

/* Forced inlining for the per-block kernels, which are instantiated twice: for a full block
 * (n = POLVIS__BLOCK, a constant trip count the compiler may vectorise) and for a shorter one. */
#if defined(__GNUC__)
#define POLVIS__INLINE __inline__ __attribute__((always_inline))
#else
#define POLVIS__INLINE
#endif

/* ---- Sized structs, the allocator, detail text (polvis.h "Sized structs"; polvis_abi.c) ------ */

/* A size tag is valid when v1 <= size <= the library's sizeof. */
static inline int polvis__size_ok(uint32_t size, size_t v1, size_t current)
{
    return size >= v1 && size <= current;
}

/* The allocator in effect: the caller's, or malloc/free when both functions are NULL. */
void *polvis__malloc(const polvis_allocator *a, size_t n);
void *polvis__calloc(const polvis_allocator *a, size_t count, size_t elem); /* NULL on overflow */
void polvis__free(const polvis_allocator *a, void *p);                      /* NULL: no-op */

/* Copy of the n bytes at s, NUL-terminated, from the allocator; NULL when out of memory. */
char *polvis__strndup(const polvis_allocator *a, const char *s, size_t n);

/* The caller's detail buffer of polvis_layout_create (buf may be NULL, size 0). */
typedef struct polvis__detail {
    char *buf;
    size_t size;
} polvis__detail;

/* Writes one printf-formatted line into the detail buffer (truncated), if there is one. */
#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
void polvis__say(const polvis__detail *d, const char *fmt, ...);

/* The caller's layout params as a full struct: `in` checked for size (BAD_PARAM with a detail line
 * otherwise), its first in->size bytes copied over the defaults, and a field or group not wholly
 * inside in->size reset to its default. NULL gives the defaults. */
polvis_result polvis__layout_params_load(const polvis_layout_params *in, polvis_layout_params *out,
                                         const polvis__detail *d);

/* The same for render params (BAD_PARAM for a bad size); the fields are not validated. */
polvis_result polvis__render_params_load(const polvis_render_params *in, polvis_render_params *out);

/* The caller's camera params (spec Appendix E) with the defaults of the fields its size lacks.
 * OK, or BAD_PARAM for a bad size (polvis_abi.c). */
polvis_result polvis__camera_params_load(const polvis_camera_params *in, polvis_camera_params *out);

/* polvis__render_params_load and then the checks of polvis_render_params_check (polvis_pixel.c):
 * OK, INVALID_ARGUMENT (in NULL) or BAD_PARAM. The batch calls use *out, never *in. */
polvis_result polvis__render_params_get(const polvis_render_params *in, polvis_render_params *out);

/* ---- Channel names (spec R1, R2; polvis_channels.c) ------------------------------------------ */

/* One parsed channel name. Spans point into the parsed name (not NUL-terminated). */
typedef struct polvis__name {
    uint32_t component;   /* 0..3 */
    int mono;             /* 1: base is S0..S3 */
    int wavelength;       /* 1: suffix is a wavelength (spec R1 pattern) */
    const char *layer;
    size_t layer_len;
    const char *suffix;   /* "" for mono */
    size_t suffix_len;
    int64_t lambda_fm;    /* spec R2; 0 unless wavelength */
} polvis__name;

/* Parses a NUL-terminated name by spec R1/R2. Returns OK for a Stokes channel, NO_STOKES for a name
 * that is ignored (not Stokes, or an alpha channel `Sk.A`), BAD_CHANNEL_NAME, BAD_WAVELENGTH or
 * OUT_OF_MEMORY (only for absurdly long digit strings). */
polvis_result polvis__parse_name(const char *name, polvis__name *out, const polvis_allocator *a);

/* spec R5: a plain decimal number of nm ("550", "550.25") to femtometres, as a double holding an
 * integer (round_half_away(strtod(text "e6"))). Returns 0 if `text` is not a plain decimal, -1 on
 * OUT_OF_MEMORY, 1 on success. */
int polvis__decimal_nm_to_fm(const char *text, double *fm, const polvis_allocator *a);

/* Converts the decimal significand `digits` (ASCII digits only, `n` of them) times 10^exp10 to the
 * nearest double with one strtod call on "<digits>e<exp10>" (no decimal point, so no locale
 * matters). Returns 0 on success, -1 on OUT_OF_MEMORY. */
int polvis__decimal_to_double(const char *digits, size_t n, long exp10, double *out,
                              const polvis_allocator *a);

/* ---- Layout (spec R3, R4; polvis_layout.c) --------------------------------------------------- */

struct polvis_layout {
    uint32_t kind;          /* POLVIS_LAYOUT_* */
    uint32_t n;             /* channels in the channel set */
    uint32_t components;    /* bit k: Sk present */
    uint32_t warnings;      /* POLVIS_WARN_* */
    int32_t handedness;     /* +1 or -1 */
    size_t name_count;      /* count given to polvis_layout_create (= plane_count) */
    char *layer;            /* without trailing '.' */
    char **suffix;          /* n suffixes as written in S0's names ("S0" for mono) */
    int64_t *lambda_fm;     /* n, spectral only (else 0) */
    double *lambda_nm;      /* n, spectral only (else 0) */
    int32_t *index;         /* 4 * n: index[k * n + i] = name index, or -1 */
    double *w;              /* n unnormalised reduction weights (spec R5) */
    double *c;              /* n unnormalised grey weights (spec R7) */
    double w_sum;           /* W = sum of w, left to right */
    double c_sum;           /* sum of c, left to right */
    char *reduction_text;   /* spec R5 record */
    polvis_allocator alloc; /* every block above came from it */
};

/* ---- Weights (spec 4, 9.1-9.2: R5, R6, R7; polvis_weights.c) -------------------------------- */

/* Sets lay->w, lay->w_sum and lay->reduction_text (spec R5, R6) for a layout whose kind, suffixes
 * and wavelengths are set and whose w and c arrays are zeroed; uses lay->c as scratch for the cell
 * widths, which polvis__grey_weights then turns into grey weights. OK, OUT_OF_MEMORY,
 * NO_SUCH_CHANNEL, BAD_BAND or BAD_WAVELENGTH (with a detail line). */
polvis_result polvis__reduction_weights(polvis_layout *lay, const polvis_layout_params *params,
                                        const polvis__detail *d);

/* Sets lay->c and lay->c_sum (spec R7) after polvis__reduction_weights. OK, BAD_CHROMATICITIES or
 * BAD_WAVELENGTH (with a detail line). */
polvis_result polvis__grey_weights(polvis_layout *lay, const polvis_layout_params *params,
                                   const polvis__detail *d);

/* Per-call constants of the reduction. w_inv (c_inv) is 1/W (1/sum c) when W is a power of two
 * whose reciprocal is a normal double, else 0: then x / W and x * w_inv are correctly rounded values
 * of the same real number (NaN and infinities alike), i.e. the same double. */
typedef struct polvis__red {
    const polvis_layout *lay;
    double w_inv, c_inv;
} polvis__red;

void polvis__red_init(polvis__red *r, const polvis_layout *lay);

/* Reduces n <= POLVIS__BLOCK pixels of row y from column x0 (spec 4.5, 9.1) into n reduced records
 * and, when causes != NULL, n pixel causes (spec 10.2). The planes have been checked. */
void polvis__reduce_block(const polvis__red *red, const polvis_plane *planes, uint32_t x0,
                          uint32_t y, size_t n, double *reduced, uint8_t *causes);

/* ---- Samples and shading (spec 2.3; R11, R13) ---------------------------------------------- */

/* Exact IEEE binary16 -> binary64 (subnormals, infinities and NaN included). The sign is ORed into
 * the bits (what negation does to the non-negative magnitude), so random signs cost no branch. */
static inline double polvis__half_to_double(uint16_t h)
{
    const uint64_t sign = (uint64_t)(h >> 15) << 63;
    const uint32_t e = (uint32_t)(h >> 10) & 0x1fu;
    const uint32_t m = (uint32_t)h & 0x3ffu;
    uint64_t bits;
    double v;
    if (e == 0) {
        v = (double)m * 0x1p-24; /* subnormal or zero: m * 2^-24, exact, sign bit clear */
        memcpy(&bits, &v, sizeof bits);
    } else if (e == 31) { /* infinity (m = 0) or NaN, payload kept */
        bits = ((uint64_t)0x7ffu << 52) | ((uint64_t)m << 42);
    } else {
        bits = ((uint64_t)(e - 15u + 1023u) << 52) | ((uint64_t)m << 42);
    }
    bits |= sign;
    memcpy(&v, &bits, sizeof v);
    return v;
}

/* The argument checks of the batch calls, one copy for every file that takes planes or RGB rows
 * (polvis_render.c): the planes the layout uses have data, a known type, reserved == 0 and byte offsets
 * within ptrdiff_t (INVALID_ARGUMENT otherwise); rows of 3 * width bytes at rgb8 + r * rgb_stride do not
 * overlap nor overflow (0 otherwise). */
polvis_result polvis__check_planes(const polvis_layout *layout, const polvis_plane *planes,
                                   size_t plane_count, uint32_t width, uint32_t rows);
int polvis__rgb_ok(const uint8_t *rgb8, ptrdiff_t rgb_stride, uint32_t width, uint32_t rows);
/* Sample (x, y) of a plane, exactly in binary64 (spec 2.3), for the per-pixel paths (polvis_render.c). */
double polvis__sample_at(const polvis_plane *pl, uint32_t x, uint32_t y);

double polvis__cie_xbar(double lambda_nm); /* spec 1.1 Appendix A.2 (polvis_cie_xz.c) */
/* Spec 1.2, section 21 (polvis_wheel.c): the linear colour W of the wheel (POLVIS_WHEEL_*, checked) at
 * the angle of (S1, S2); the wheels' linear colours (polvis_wheel_table.c, generated from Appendix F). */
void polvis__wheel_colour(uint32_t wheel, double s1, double s2, double c[3]);
/* The colour W of a wheel's cell, given as trunc(u) of the rule's u: the hue step 0..178 of `hsv` (21.2),
 * or for `cyclic` (21.3) the entry u mod 256 (u = 256 wraps to entry 0); i.e. polvis__wheel_colour of an
 * angle in that cell. */
void polvis__wheel_cell(uint32_t wheel, unsigned cell, double c[3]);
extern const double polvis__wheel_cbc1_lin[256][3]; /* (21.4) of each entry of CET-CBC1 */
extern const double polvis__wheel_hsv_lin[256];     /* (21.4) of code / 255 */
/* Spec 1.2, 22.1 (polvis_pixel.c): the palette colours [palette][K1+, K1-, K2+, K2-][R, G, B]. */
extern const double polvis__palette_k[2][4][3];
double polvis__cie_zbar(double lambda_nm);

/* Shades n reduced records (stride POLVIS_REDUCED_STRIDE) to n RGB byte triples. `params` has been
 * checked; causes may be NULL unless the mode is SANITY, and every cause is < CAUSE_COUNT
 * (polvis_pixel.c). */
void polvis__shade_run(const polvis_render_params *params, const double *reduced,
                       const uint8_t *causes, size_t n, uint8_t *rgb);

#endif /* POLVIS_INTERNAL_H */
