/* exrgen - turns a text manifest plus raw float64 planes into one OpenEXR file.
 *
 * The one tool that writes the synthetic Stokes EXR inputs of the conformance corpus and of the CLI
 * tests. The manifest format is documented in conformance/gen/README.md and by `exrgen --help`.
 * Writing goes through tools/common/tool_exrwrite.c (OpenEXRCore, exact round-to-nearest-even conversion).
 *
 * Exit status: 0 written, 1 usage error, 2 bad manifest or raw file (one line "exrgen: FILE:LINE: cause"),
 * 4 the output could not be written (no partial file is left).
 */
#include "tool_exrwrite.h"
#include "tool_msg.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define EXRGEN_VERSION "1.0"

enum { EXIT_OK = 0, EXIT_USAGE = 1, EXIT_MANIFEST = 2, EXIT_WRITE = 4 };

static const char usage_text[] =
    "usage: exrgen MANIFEST -o OUT.exr\n"
    "       exrgen --help | --version\n"
    "\n"
    "Writes one OpenEXR file described by the text MANIFEST. Pixel values come from raw files of\n"
    "little-endian IEEE float64 values and are converted to the storage type with round-to-nearest-even.\n"
    "\n"
    "Manifest (one directive per line; blank lines and lines starting with '#' are ignored):\n"
    "  part [NAME]                   start a part (required first directive; NAME required if >1 part)\n"
    "  size W H                      data window size (required)\n"
    "  origin XMIN YMIN              data window origin (default 0 0)\n"
    "  display XMIN YMIN XMAX YMAX   display window, inclusive (default: the data window)\n"
    "  compression none|rle|zips|zip|piz|pxr24|b44|b44a|dwaa|dwab   (default zip;\n"
    "                                dwaa/dwab need an OpenEXRCore that can write them: 3.1 cannot)\n"
    "  tiles TW TH                   tiled part, one level (default: scanline)\n"
    "  lineorder increasing|decreasing                              (default increasing)\n"
    "  attr-string NAME VALUE        string attribute; only polarisationHandedness is supported;\n"
    "                                VALUE is the rest of the line, verbatim (may be empty)\n"
    "  attr-chromaticities RX RY GX GY BX BY WX WY\n"
    "  deep                          make this part deep scanline (one sample per pixel, always\n"
    "                                uncompressed; only for files polvis-c must refuse)\n"
    "  channel NAME half|float|uint RAWFILE [XS YS]\n"
    "                                RAWFILE relative to the manifest's folder: (W/XS)*(H/YS) float64\n"
    "                                values, row-major, row 0 = minimum y; XS YS default 1 1\n"
    "\n"
    "Exit status: 0 written, 1 usage error, 2 bad manifest or raw file (one line naming FILE:LINE and\n"
    "the cause), 4 write error (no partial output file is left).\n";

typedef struct gen_channel {
    char *name;
    int type;
    char *raw;      /* path as written in the manifest */
    int xs, ys;
    int line;
    double *data;
} gen_channel;

typedef struct gen_part {
    char *name;
    int line;
    int has_size, has_origin, has_display, has_comp, has_tiles, has_order, has_hand, has_chroma, deep;
    uint32_t w, h;
    int32_t x0, y0;
    int32_t d[4];
    int comp;
    uint32_t tw, th;
    int decreasing;
    char *hand;
    float chroma[8];
    gen_channel *ch;
    size_t nch, cap;
} gen_part;

typedef struct gen_ctx {
    const char *file;
    int line;
    gen_part *parts;
    size_t nparts, cap;
} gen_ctx;

static void die_manifest(const gen_ctx *g, const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "exrgen: %s:%d: ", g->file, g->line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(EXIT_MANIFEST);
}

static void *xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (q == NULL) {
        fprintf(stderr, "exrgen: out of memory\n");
        exit(EXIT_WRITE);
    }
    return q;
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = (char *)xrealloc(NULL, n);
    memcpy(d, s, n);
    return d;
}

/* Splits off the next blank-separated token of *s (NULL at the end of the line). */
static char *next_token(char **s)
{
    char *p = *s, *t;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p == '\0') {
        *s = p;
        return NULL;
    }
    t = p;
    while (*p != '\0' && *p != ' ' && *p != '\t')
        p++;
    if (*p != '\0')
        *p++ = '\0';
    *s = p;
    return t;
}

static long long parse_int(const gen_ctx *g, const char *what, const char *tok, long long lo, long long hi)
{
    char *end;
    long long v;
    if (tok == NULL)
        die_manifest(g, "missing %s", what);
    errno = 0;
    v = strtoll(tok, &end, 10);
    if (errno != 0 || end == tok || *end != '\0' || v < lo || v > hi)
        die_manifest(g, "bad %s '%s' (an integer in [%lld, %lld])", what, tok, lo, hi);
    return v;
}

static void no_more(const gen_ctx *g, char **s, const char *directive)
{
    char *t = next_token(s);
    if (t != NULL)
        die_manifest(g, "unexpected '%s' after %s", t, directive);
}

static gen_part *cur_part(gen_ctx *g, const char *directive)
{
    if (g->nparts == 0)
        die_manifest(g, "'%s' before the first 'part' (a manifest starts with 'part [NAME]')", directive);
    return &g->parts[g->nparts - 1];
}

static void once(const gen_ctx *g, int *flag, const char *directive)
{
    if (*flag)
        die_manifest(g, "'%s' given twice in one part", directive);
    *flag = 1;
}

static const char *const comp_names[] = {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};

/* ---- The directives: one function each, called with the current part and the rest of the line ---- */

typedef void (*directive_fn)(gen_ctx *g, gen_part *p, const char *kw, char **s);

/* part [NAME]: a new part (the only directive that needs no current part). */
static void start_part(gen_ctx *g, char **s)
{
    char *name = next_token(s);
    gen_part *p;
    size_t i;
    no_more(g, s, "part NAME");
    if (g->nparts == g->cap) {
        g->cap = g->cap ? 2 * g->cap : 4;
        g->parts = (gen_part *)xrealloc(g->parts, g->cap * sizeof *g->parts);
    }
    p = &g->parts[g->nparts++];
    memset(p, 0, sizeof *p);
    p->line = g->line;
    p->comp = 3;
    if (name != NULL) {
        for (i = 0; i + 1 < g->nparts; i++)
            if (g->parts[i].name && strcmp(g->parts[i].name, name) == 0)
                die_manifest(g, "duplicate part name '%s'", name);
        p->name = xstrdup(name);
    }
}

static void d_size(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    once(g, &p->has_size, kw);
    p->w = (uint32_t)parse_int(g, "width", next_token(s), 1, INT32_MAX);
    p->h = (uint32_t)parse_int(g, "height", next_token(s), 1, INT32_MAX);
    no_more(g, s, kw);
}

static void d_origin(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    once(g, &p->has_origin, kw);
    p->x0 = (int32_t)parse_int(g, "XMIN", next_token(s), INT32_MIN / 2, INT32_MAX / 2);
    p->y0 = (int32_t)parse_int(g, "YMIN", next_token(s), INT32_MIN / 2, INT32_MAX / 2);
    no_more(g, s, kw);
}

static void d_display(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    static const char *const what[4] = {"XMIN", "YMIN", "XMAX", "YMAX"};
    int i;
    once(g, &p->has_display, kw);
    for (i = 0; i < 4; i++)
        p->d[i] = (int32_t)parse_int(g, what[i], next_token(s), INT32_MIN / 2, INT32_MAX / 2);
    if (p->d[2] < p->d[0] || p->d[3] < p->d[1])
        die_manifest(g, "empty display window (XMAX < XMIN or YMAX < YMIN)");
    no_more(g, s, kw);
}

static void d_compression(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    char *t = next_token(s);
    int i;
    once(g, &p->has_comp, kw);
    if (t == NULL)
        die_manifest(g, "missing compression name");
    for (i = 0; i < 10; i++)
        if (strcmp(t, comp_names[i]) == 0)
            break;
    if (i == 10)
        die_manifest(g, "unknown compression '%s' (none rle zips zip piz pxr24 b44 b44a dwaa dwab)", t);
    p->comp = i;
    no_more(g, s, kw);
}

static void d_tiles(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    once(g, &p->has_tiles, kw);
    p->tw = (uint32_t)parse_int(g, "tile width", next_token(s), 1, INT32_MAX);
    p->th = (uint32_t)parse_int(g, "tile height", next_token(s), 1, INT32_MAX);
    no_more(g, s, kw);
}

static void d_lineorder(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    char *t = next_token(s);
    once(g, &p->has_order, kw);
    if (t != NULL && strcmp(t, "increasing") == 0)
        p->decreasing = 0;
    else if (t != NULL && strcmp(t, "decreasing") == 0)
        p->decreasing = 1;
    else
        die_manifest(g, "bad line order '%s' (increasing or decreasing)", t ? t : "");
    no_more(g, s, kw);
}

static void d_attr_string(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    char *name = next_token(s);
    (void)kw;
    if (name == NULL)
        die_manifest(g, "missing attribute name");
    if (strcmp(name, "polarisationHandedness") != 0)
        die_manifest(g, "unsupported string attribute '%s' (only polarisationHandedness)", name);
    once(g, &p->has_hand, "attr-string polarisationHandedness");
    while (**s == ' ' || **s == '\t')
        (*s)++;
    p->hand = xstrdup(*s); /* the rest of the line, verbatim */
}

static void d_attr_chromaticities(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    int i;
    once(g, &p->has_chroma, kw);
    for (i = 0; i < 8; i++) {
        char *t = next_token(s), *end;
        double v;
        if (t == NULL)
            die_manifest(g, "attr-chromaticities needs 8 numbers (RX RY GX GY BX BY WX WY)");
        errno = 0;
        v = strtod(t, &end);
        if (errno != 0 || end == t || *end != '\0' || !isfinite(v))
            die_manifest(g, "bad chromaticity '%s'", t);
        p->chroma[i] = (float)v;
    }
    no_more(g, s, kw);
}

static void d_deep(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    once(g, &p->deep, kw);
    no_more(g, s, kw);
}

/* channel NAME half|float|uint RAWFILE [XS YS] (the raw file is read after the whole manifest). */
static void d_channel(gen_ctx *g, gen_part *p, const char *kw, char **s)
{
    char *name = next_token(s), *type = next_token(s), *raw = next_token(s), *t;
    gen_channel *c;
    size_t i;
    (void)kw;
    if (name == NULL || type == NULL || raw == NULL)
        die_manifest(g, "usage: channel NAME half|float|uint RAWFILE [XS YS]");
    for (i = 0; i < p->nch; i++)
        if (strcmp(p->ch[i].name, name) == 0)
            die_manifest(g, "duplicate channel '%s'", name);
    if (strlen(name) > 255)
        die_manifest(g, "channel name longer than 255 bytes");
    if (p->nch == p->cap) {
        p->cap = p->cap ? 2 * p->cap : 8;
        p->ch = (gen_channel *)xrealloc(p->ch, p->cap * sizeof *p->ch);
    }
    c = &p->ch[p->nch++];
    memset(c, 0, sizeof *c);
    c->name = xstrdup(name);
    c->raw = xstrdup(raw);
    c->line = g->line;
    if (strcmp(type, "half") == 0)
        c->type = TOOL_EXR_HALF;
    else if (strcmp(type, "float") == 0)
        c->type = TOOL_EXR_FLOAT;
    else if (strcmp(type, "uint") == 0)
        c->type = TOOL_EXR_UINT;
    else
        die_manifest(g, "unknown channel type '%s' (half, float or uint)", type);
    c->xs = c->ys = 1;
    t = next_token(s);
    if (t != NULL) {
        c->xs = (int)parse_int(g, "XS", t, 1, 1 << 16);
        c->ys = (int)parse_int(g, "YS", next_token(s), 1, 1 << 16);
    }
    no_more(g, s, "channel");
}

static const struct {
    const char *kw;
    directive_fn fn;
} directives[] = {
    {"size", d_size}, {"origin", d_origin}, {"display", d_display}, {"compression", d_compression},
    {"tiles", d_tiles}, {"lineorder", d_lineorder}, {"attr-string", d_attr_string},
    {"attr-chromaticities", d_attr_chromaticities}, {"deep", d_deep}, {"channel", d_channel},
};

static void parse_line(gen_ctx *g, char *line)
{
    char *s = line, *kw;
    gen_part *p;
    size_t i, n = strlen(line);
    while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r'))
        line[--n] = '\0';
    kw = next_token(&s);
    if (kw == NULL || kw[0] == '#')
        return;
    if (strcmp(kw, "part") == 0) {
        start_part(g, &s);
        return;
    }
    p = cur_part(g, kw); /* before the name is checked: "'foo' before the first 'part'" */
    for (i = 0; i < sizeof directives / sizeof directives[0]; i++)
        if (strcmp(kw, directives[i].kw) == 0) {
            directives[i].fn(g, p, kw, &s);
            return;
        }
    die_manifest(g, "unknown directive '%s'", kw);
}

/* Reads the raw file of channel c of part p (after the whole manifest is parsed). */
static void load_raw(gen_ctx *g, const char *dir, const gen_part *p, gen_channel *c)
{
    char *path;
    FILE *f;
    size_t n, i;
    unsigned char b[8];
    long end;

    g->line = c->line;
    if (p->w % (uint32_t)c->xs != 0 || p->h % (uint32_t)c->ys != 0)
        die_manifest(g, "channel %s: size %ux%u is not a multiple of the sampling %dx%d", c->name,
                     (unsigned)p->w, (unsigned)p->h, c->xs, c->ys);
    n = (size_t)(p->w / (uint32_t)c->xs) * (size_t)(p->h / (uint32_t)c->ys);
    if (c->raw[0] == '/' || dir[0] == '\0') {
        path = xstrdup(c->raw);
    } else {
        path = (char *)xrealloc(NULL, strlen(dir) + strlen(c->raw) + 2);
        sprintf(path, "%s/%s", dir, c->raw);
    }
    f = fopen(path, "rb");
    if (f == NULL)
        die_manifest(g, "channel %s: cannot open %s: %s", c->name, path, strerror(errno));
    if (fseek(f, 0, SEEK_END) != 0 || (end = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0)
        die_manifest(g, "channel %s: cannot read %s", c->name, path);
    if ((unsigned long)end != (unsigned long)(n * 8))
        die_manifest(g, "channel %s: %s holds %ld bytes, expected %zu (%zu float64 values)", c->name, path,
                     end, n * 8, n);
    c->data = (double *)xrealloc(NULL, n * sizeof *c->data);
    for (i = 0; i < n; i++) {
        uint64_t u = 0;
        int k;
        if (fread(b, 1, 8, f) != 8)
            die_manifest(g, "channel %s: short read from %s", c->name, path);
        for (k = 7; k >= 0; k--)
            u = (u << 8) | b[k];
        memcpy(&c->data[i], &u, sizeof u);
    }
    fclose(f);
    free(path);
}

/* ---- main, step by step ----------------------------------------------------------------------- */

/* The command line. Returns -1 to go on with *manifest and *out set, else the exit status (after
 * --help, --version or the usage error). */
static int parse_args(int argc, char **argv, const char **manifest, const char **out)
{
    int a;
    for (a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--help") == 0 || strcmp(argv[a], "-h") == 0) {
            fputs(usage_text, stdout);
            return EXIT_OK;
        } else if (strcmp(argv[a], "--version") == 0) {
            printf("exrgen %s\n", EXRGEN_VERSION);
            return EXIT_OK;
        } else if (strcmp(argv[a], "-o") == 0) {
            if (a + 1 >= argc || *out != NULL) {
                fprintf(stderr, "exrgen: -o needs one output path\n%s", usage_text);
                return EXIT_USAGE;
            }
            *out = argv[++a];
        } else if (argv[a][0] == '-' && argv[a][1] != '\0') {
            fprintf(stderr, "exrgen: unknown option '%s'\n%s", argv[a], usage_text);
            return EXIT_USAGE;
        } else if (*manifest == NULL) {
            *manifest = argv[a];
        } else {
            fprintf(stderr, "exrgen: more than one manifest given\n%s", usage_text);
            return EXIT_USAGE;
        }
    }
    if (*manifest == NULL || *out == NULL || (*out)[0] == '\0') {
        fprintf(stderr, "exrgen: need MANIFEST and -o OUT.exr\n%s", usage_text);
        return EXIT_USAGE;
    }
    return -1;
}

/* Every line of the manifest into g (a bad line exits through die_manifest). 0 or EXIT_MANIFEST. */
static int read_manifest(gen_ctx *g, const char *manifest)
{
    FILE *f;
    char *line = NULL;
    size_t linecap = 0;
    memset(g, 0, sizeof *g);
    g->file = manifest;
    f = fopen(manifest, "r");
    if (f == NULL) {
        fprintf(stderr, "exrgen: %s: cannot open: %s\n", manifest, strerror(errno));
        return EXIT_MANIFEST;
    }
    while (getline(&line, &linecap, f) >= 0) {
        g->line++;
        if (strlen(line) == 0)
            continue;
        parse_line(g, line);
    }
    if (ferror(f)) {
        fprintf(stderr, "exrgen: %s: read error\n", manifest);
        return EXIT_MANIFEST;
    }
    fclose(f);
    free(line);
    g->line++;
    if (g->nparts == 0)
        die_manifest(g, "no 'part' directive (the manifest describes no image)");
    return 0;
}

/* The manifest's folder ("" for a bare name; "/" for a file in the root): raw files are relative to it. */
static char *manifest_dir(const char *manifest)
{
    char *dir = xstrdup(manifest), *slash = strrchr(dir, '/');
    if (slash != NULL)
        slash[slash == dir ? 1 : 0] = '\0';
    else
        dir[0] = '\0';
    return dir;
}

/* What a part must have once the whole manifest is read (errors name the part's line). */
static void check_part(gen_ctx *g, const gen_part *p)
{
    g->line = p->line;
    if (!p->has_size)
        die_manifest(g, "part %s has no 'size W H'", p->name ? p->name : "(unnamed)");
    if (p->nch == 0)
        die_manifest(g, "part %s has no channel", p->name ? p->name : "(unnamed)");
    if (g->nparts > 1 && p->name == NULL)
        die_manifest(g, "a file with several parts needs a NAME on every 'part'");
    if (p->deep && p->has_tiles)
        die_manifest(g, "deep tiled parts are not supported");
}

/* The raw values of one channel, checked against the part: sampling and uint range. */
static void load_channel(gen_ctx *g, const char *dir, const gen_part *p, gen_channel *gc)
{
    load_raw(g, dir, p, gc);
    if ((gc->xs != 1 || gc->ys != 1) && (p->has_tiles || p->deep))
        die_manifest(g, "channel %s: subsampling needs a flat scanline part", gc->name);
    if (gc->xs != 1 || gc->ys != 1) {
        if (p->x0 % gc->xs != 0 || p->y0 % gc->ys != 0)
            die_manifest(g, "channel %s: origin must be a multiple of the sampling", gc->name);
    }
    if (gc->type == TOOL_EXR_UINT) {
        size_t k, n = (size_t)(p->w / (uint32_t)gc->xs) * (p->h / (uint32_t)gc->ys);
        for (k = 0; k < n; k++) {
            double v = gc->data[k];
            if (!(v >= 0.0 && v <= 4294967295.0) || v != floor(v))
                die_manifest(g, "channel %s: value %.17g (index %zu) is not an integer in [0, 2^32-1]",
                             gc->name, v, k);
        }
    }
}

/* The writer's description of a part (tool_exrwrite.h) and of its channels (ch: p->nch entries). */
static void describe_part(tool_exr_part *q, const gen_part *p, tool_exr_channel *ch)
{
    size_t c;
    for (c = 0; c < p->nch; c++) {
        const gen_channel *gc = &p->ch[c];
        ch[c].name = gc->name;
        ch[c].data = gc->data;
        ch[c].data_f32 = NULL;
        ch[c].pixel_type = gc->type;
        ch[c].x_sampling = gc->xs;
        ch[c].y_sampling = gc->ys;
    }
    memset(q, 0, sizeof *q);
    q->name = p->name;
    q->width = p->w;
    q->height = p->h;
    q->x_min = p->x0;
    q->y_min = p->y0;
    q->has_display = p->has_display;
    q->disp_x_min = p->d[0];
    q->disp_y_min = p->d[1];
    q->disp_x_max = p->d[2];
    q->disp_y_max = p->d[3];
    q->compression = p->comp;
    q->tiled = p->has_tiles;
    q->tile_w = p->tw;
    q->tile_h = p->th;
    q->decreasing_y = p->decreasing;
    q->handedness = p->hand;
    q->chromaticities = p->has_chroma ? p->chroma : NULL;
    q->deep = p->deep;
    q->channel_count = p->nch;
    q->channels = ch;
}

static void free_manifest(gen_ctx *g, tool_exr_channel **chans)
{
    size_t i, c;
    for (i = 0; i < g->nparts; i++) {
        gen_part *p = &g->parts[i];
        for (c = 0; c < p->nch; c++) {
            free(p->ch[c].name);
            free(p->ch[c].raw);
            free(p->ch[c].data);
        }
        free(p->ch);
        free(p->name);
        free(p->hand);
        free(chans[i]);
    }
    free(g->parts);
    free(chans);
}

int main(int argc, char **argv)
{
    const char *manifest = NULL, *out = NULL;
    gen_ctx g;
    char *dir, err[512];
    size_t i, c;
    tool_exr_part *parts;
    tool_exr_channel **chans;
    int st;

    tool_set_program("exrgen");
    st = parse_args(argc, argv, &manifest, &out);
    if (st >= 0)
        return st;
    st = read_manifest(&g, manifest);
    if (st)
        return st;
    dir = manifest_dir(manifest);
    parts = (tool_exr_part *)xrealloc(NULL, g.nparts * sizeof *parts);
    chans = (tool_exr_channel **)xrealloc(NULL, g.nparts * sizeof *chans);
    for (i = 0; i < g.nparts; i++) { /* part by part: its checks, then its raw files */
        gen_part *p = &g.parts[i];
        check_part(&g, p);
        chans[i] = (tool_exr_channel *)xrealloc(NULL, p->nch * sizeof **chans);
        for (c = 0; c < p->nch; c++)
            load_channel(&g, dir, p, &p->ch[c]);
        describe_part(&parts[i], p, chans[i]);
    }
    st = tool_exr_write(out, parts, g.nparts, err, sizeof err);
    free_manifest(&g, chans);
    free(parts);
    free(dir);
    if (st != 0) {
        tool_error(out, "%s", err);
        return EXIT_WRITE;
    }
    return EXIT_OK;
}
