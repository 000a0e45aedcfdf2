"""test_output_set.py - the end-to-end tests of the output set of --all (cli/output_set.c): the plots,
keys and contact sheet it writes, the same pixels as --mode, and all or none: a blocked key, sheet or
plot name writes nothing, and a failed decode removes the folder the run made; every tile of the sheet
is the shrink of one plot (its tiles are held deflated while the plots stream).

Expected values: the file list of polvis-c(1) (--all), the codes of expected.py (the spec's
worked_examples.py), the tiles shrunk here from the plots' PNGs by the rule of tools/draw/tool_plot.c.
"""

import os
import shutil

import expected as ex
from checks import expect_image, read_png, render
from fixtures import exr_header, good_mono, hostile, ramp
from harness import check, test


@test("all-outputs")
def t_all(c):
    d = c.newdir("all")
    src = os.path.join(d, "scene.exr")
    shutil.copy(good_mono(c), src)
    out = os.path.join(d, "out")
    os.mkdir(out)
    c.pv_ok("--all", src, "-o", out + "/")
    want = {"scene.%s.%s.png" % (m, o) for m in ex.MODES for o in ex.OVERLAYS}
    want |= {"scene.%s.key.png" % m for m in ex.MODES} | {"scene.sheet.png"}
    # spec 1.1: the intensity and H/V polariser images, s1..s3 in every composition and their keys
    want |= {"scene.intensity.png", "scene.polariser.h.png", "scene.polariser.v.png"}
    want |= {"scene.s%d.%s.png" % (j, o) for j in (1, 2, 3) for o in ex.OVERLAYS + ("key",)}
    # spec 1.2: aolp and aolp-dolp in every composition and their keys, the intensity maps (diffuse = imin)
    want |= {"scene.%s.%s.png" % (m, o) for m in ("aolp", "aolp-dolp") for o in ex.OVERLAYS + ("key",)}
    want |= {"scene.imax.png", "scene.imin.png", "scene.specular.png"}
    got = set(os.listdir(out))
    check(got == want, "--all wrote %d files; missing %s, unexpected %s" % (len(got), sorted(want - got), sorted(got - want)))
    for f in sorted(got):
        read_png(os.path.join(out, f))
    single = render(c, src, "--mode", "top", "--overlay", "direct")
    allone = read_png(os.path.join(out, "scene.top.direct.png"))
    check(single.rgb == allone.rgb, "--all's top.direct differs from --mode top --overlay direct")
    expect_image(read_png(os.path.join(out, "scene.dop.none.png")), 8, 40, ramp(8, 40), "half")


@test("fault-all-blocked-name")
def t_fault_all_blocked(c):
    # issue 12: with --all, a blocked key or sheet name gave exit 4 after 16-20 files were written. Every
    # destination is opened first now, and the files are renamed into place only when all are written.
    src = good_mono(c)
    for blocked in ("good.sheet.png", "good.dop.key.png", "good.s3.luminance.png"):
        d = c.newdir("blocked")
        os.mkdir(os.path.join(d, blocked))
        rc, _, err = c.pv("-q", "--all", src, "-o", d + "/")
        check(rc == 4, "%s blocked: exit %d, want 4 (%s)" % (blocked, rc, err.strip()[:200]))
        check(len(err.strip().splitlines()) == 1 and blocked in err, "%s blocked: message %r" % (blocked, err))
        check(sorted(os.listdir(d)) == [blocked], "%s blocked: the folder holds %s" % (blocked, sorted(os.listdir(d))[:8]))
    # unblocked, the same run writes everything
    d = c.newdir("unblocked")
    c.pv_ok("-q", "--all", src, "-o", d + "/")
    check(len(os.listdir(d)) == CLI_ALL_FILES, "%d files, want %d" % (len(os.listdir(d)), CLI_ALL_FILES))


# plots (15 + 3 filter images + 9 of s1..s3 + 6 of aolp, aolp-dolp + 3 intensity maps), 10 keys, the sheet
CLI_ALL_FILES = 36 + 10 + 1


@test("fault-all-failed-decode-no-folder")
def t_fault_all_decode(c):
    # issue 12: a failed decode left the newly created empty output folder. It is removed now (a folder
    # that existed before stays, unchanged).
    p = hostile(c, "nodata.exr", exr_header(8, 8, [("S0", 1), ("S1", 1), ("S2", 1), ("S3", 1)]))
    d = c.newdir("nofolder")
    out = os.path.join(d, "new")
    rc, _, err = c.pv("-q", "--all", p, "-o", out + "/")
    check(rc == 2, "exit %d, want 2 (%s)" % (rc, err.strip()[:200]))
    check(not os.path.exists(out), "the folder %s was left behind: %s" % (out, os.listdir(out) if os.path.isdir(out) else ""))
    os.mkdir(out)
    rc, _, err = c.pv("-q", "--all", p, "-o", out + "/")
    check(rc == 2 and os.path.isdir(out) and os.listdir(out) == [], "existing folder: exit %d, %s" % (rc, os.listdir(out)))


MITSUBA_12 = ",".join("%s.%s" % (m, o) for o in ("none", "direct", "luminance") for m in ("dop", "top", "plane", "chirality"))
# the files of spec 1.2 in --all (polvis-c(1)): aolp and aolp-dolp in every composition with their keys, the
# intensity maps (diffuse is imin, written once)
V12_FILES = ",".join(["%s.%s" % (m, o) for m in ("aolp", "aolp-dolp") for o in ("none", "direct", "luminance", "key")]
                     + ["imax", "imin", "specular"])


@test("outputs-part-of-all")
def t_outputs(c):
    """--outputs writes exactly the files of --all it names, with --all's pixels (the sheet too: every plot
    is shaded for its tile); a name --all does not write is a usage error (exit 1, nothing written)."""
    d = c.newdir("outputs")
    src = os.path.join(d, "scene.exr")
    shutil.copy(good_mono(c), src)
    full = os.path.join(d, "all")
    c.pv_ok("-q", "--all", src, "-o", full + "/")
    cases = (MITSUBA_12, "intensity,polariser.v,s2.raw.none", "s3.luminance,chirality.key,sheet", "sheet",
             "dop.none,dop.none", V12_FILES, "aolp.direct,imin,aolp-dolp.key,sheet")
    for i, names in enumerate(cases):
        out = os.path.join(d, "o%d" % i)
        if "raw" in names:  # not a file of --all (--raw makes s1..s3 raw under the same names)
            rc, _, err = c.pv("--outputs", names, src, "-o", out + "/")
            check(rc == 1 and "'s2.raw.none'" in err and len(err.strip().splitlines()) == 1,
                  "--outputs %s: exit %d, %r" % (names, rc, err.strip()))
            check(not os.path.exists(out), "a refused --outputs made %s" % out)
            continue
        c.pv_ok("-q", "--outputs", names, src, "-o", out + "/")
        want = {"scene.%s.png" % n for n in names.split(",")}
        got = set(os.listdir(out))
        check(got == want, "--outputs %s wrote %s, want %s" % (names, sorted(got), sorted(want)))
        for f in got & want:
            check(read_png(os.path.join(out, f)).rgb == read_png(os.path.join(full, f)).rgb,
                  "--outputs %s: %s differs from --all's" % (names, f))
    check(len(MITSUBA_12.split(",")) == 12, "the 12 plots of Mitsuba's three runs")
    for bad in ("", "dop", "dop.none,", "sheet.png", "mitsuba.dop.none", "diffuse", "imax.none", "aolp"):
        rc, _, err = c.pv("--outputs", bad, src, "-o", os.path.join(d, "bad") + "/")
        check(rc == 1 and "--outputs" in err, "--outputs %r: exit %d, %r" % (bad, rc, err.strip()))
    check(not os.path.exists(os.path.join(d, "bad")), "a refused --outputs made its folder")
    rc, _, err = c.pv("--outputs", "dop.none", src)
    check(rc == 1 and "--outputs needs -o DIR/" in err, "--outputs without -o: exit %d, %r" % (rc, err.strip()))


def shrink(p, tmax=512):
    """A plot's contact sheet tile by the rule of tools/draw/tool_plot.c, computed here from its PNG: the
    factor is the least integer that brings both sides within 512; each tile pixel is the rounded mean
    ((sum + n/2) // n) of its factor x factor block, the last short block of rows padded by repeating the
    plot's last row, the last short block of columns averaged over the columns it has."""
    f = max(-(-p.w // tmax), -(-p.h // tmax), 1)
    tw, th = -(-p.w // f), -(-p.h // f)
    out = bytearray()
    for ty in range(th):
        ys = [min(y, p.h - 1) for y in range(ty * f, ty * f + f)]
        for tx in range(tw):
            xs = range(tx * f, min(p.w, tx * f + f))
            n = len(xs) * f
            for ch in range(3):
                s = sum(p.rgb[3 * (y * p.w + x) + ch] for y in ys for x in xs)
                out.append((s + n // 2) // n)
    return tw, th, bytes(out)


@test("all-sheet-tiles")
def t_all_sheet_tiles(c):
    # issue 23: the tiles are held deflated while the plots stream (tools/draw/tool_tile.c) and read back
    # as the sheet is written. Every cell of the sheet (3 columns, 12 rows under a 14-px title and a 4-px
    # gutter, cells as large as the largest tile, a tile centred in its cell, a 14-px caption and a 4-px
    # gutter below) must be the shrink of one of the 36 plots, each plot's once; 601 x 41 pixels: a factor
    # of 2 with a short last block of rows and of columns; 1201 x 40: a factor of 3, the last block of
    # rows one row repeated twice (tool_plot.c sums a block's rows in 16-bit column sums first).
    for w, h in ((601, 41), (1201, 40)):
        check_sheet_tiles(c, w, h)


def check_sheet_tiles(c, w, h):
    gen = os.path.join(c.build, "polvis-bench-gen")
    d = c.newdir("sheettiles%d" % w)
    src = os.path.join(d, "m.exr")
    rc, _, err = c.run([gen, "mono4", str(w), str(h), src])
    check(rc == 0, "polvis-bench-gen: %s" % err.strip()[:200])
    out = os.path.join(d, "out")
    c.pv_ok("-q", "--all", src, "-o", out + "/")
    names = [f for f in os.listdir(out) if f.endswith(".png") and ".key." not in f and not f.endswith(".sheet.png")]
    check(len(names) == 36, "%d plots" % len(names))
    tiles = {}
    for f in names:
        tiles.setdefault(shrink(read_png(os.path.join(out, f))), []).append(f)
    cw = max(t[0] for t in tiles)
    ch = max(t[1] for t in tiles)
    sheet = read_png(os.path.join(out, "m.sheet.png"))
    check(sheet.h == 18 + 12 * (ch + 18), "sheet %dx%d for cells of %dx%d" % (sheet.w, sheet.h, cw, ch))
    for r in range(12):
        for col in range(3):
            y0, found = 18 + r * (ch + 18), None
            for (tw, th, px) in tiles:
                x0 = 4 + col * (cw + 4) + (cw - tw) // 2
                cell = b"".join(sheet.rgb[3 * ((y0 + y) * sheet.w + x0):3 * ((y0 + y) * sheet.w + x0 + tw)] for y in range(th))
                if cell == px and tiles[(tw, th, px)]:
                    found = tiles[(tw, th, px)].pop()
                    break
            check(found, "sheet cell (row %d, column %d) is no plot's shrink" % (r, col))
