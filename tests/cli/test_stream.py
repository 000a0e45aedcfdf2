"""test_stream.py - the end-to-end test of the band scheduler (tools/stream): the same image data and
chunks (checks.same_png) at -j 1 and -j 2 in every mode, run after run, and the right pixels; every
file of --all byte for byte at -j 1, -j 2 and -j 3 (zlib level 6).

Expected values: the codes of expected.py (the spec's worked_examples.py).
"""

import math
import os

import expected as ex
from checks import expect_image, read_png, same_png
from fixtures import mono_channels
from harness import check, test


@test("determinism-and-threads")
def t_det(c):
    w, h = 64, 200
    fn = lambda x, y: (1.0 + 0.01 * x, math.sin(0.1 * x + 0.05 * y) * 0.5, math.cos(0.07 * y) * 0.5, 0.3 * math.sin(0.2 * x))  # noqa: E731
    exr = c.exr("det", [{"w": w, "h": h, "compression": "zip", "channels": mono_channels(w, h, fn, "half")}])
    d = c.newdir("det")
    outs = []
    for i, j in enumerate(("1", "2", "2", "1")):
        o = os.path.join(d, "o%d.png" % i)
        c.pv_ok("--mode", "top", "--overlay", "luminance", "--exposure", "auto", "-j", j, exr, "-o", o)
        outs.append(o)
    check(all(same_png(outs[0], o) for o in outs[1:]), "outputs differ between runs / -j 1 and -j 2")
    o = os.path.join(d, "o0.png")
    expect_image(read_png(o), w, h, fn, "half", "top", "luminance",
                 float(read_png(o).text["polvis:exposure"]), tol=1)
    for mode in ex.MODES:
        a, b = os.path.join(d, "a.png"), os.path.join(d, "b.png")
        c.pv_ok("--mode", mode, "-j", "1", exr, "-o", a)
        c.pv_ok("--mode", mode, "-j", "2", exr, "-o", b)
        check(same_png(a, b), "%s: -j 1 and -j 2 differ" % mode)
        expect_image(read_png(a), w, h, fn, "half", mode)


@test("all-threads-same-bytes")
def t_all_threads(c):
    """--all at -j1, -j2 and -j3 writes the same bytes into every file (zlib level 6 is deterministic): the
    scheduler runs many sinks (one per group of plots) over bands of 16 rows, the oldest band's sinks
    first (tool_stream.c), each sink's bands in order whatever thread runs them."""
    w, h = 96, 150  # ZIP: bands of 16 rows, the last one short
    fn = lambda x, y: (1.0 + 0.01 * x, math.sin(0.1 * x + 0.05 * y) * 0.6, math.cos(0.07 * y) * 0.5, 0.3 * math.sin(0.2 * x))  # noqa: E731
    exr = c.exr("allj", [{"w": w, "h": h, "compression": "zip", "channels": mono_channels(w, h, fn, "float")}])
    d = c.newdir("allj")
    outs = {}
    for j in ("1", "2", "3", "2"):
        o = os.path.join(d, "j%s-%d" % (j, len(outs)))
        c.pv_ok("-q", "--all", "--png-level", "6", "-j", j, exr, "-o", o + "/")
        outs[o] = {n: open(os.path.join(o, n), "rb").read() for n in sorted(os.listdir(o))}
    runs = list(outs.values())
    check(len(runs[0]) == 47, "--all wrote %d files, want 47" % len(runs[0]))
    for o, files in list(outs.items())[1:]:
        check(sorted(files) == sorted(runs[0]), "%s: other file names" % os.path.basename(o))
        diff = [n for n in files if files[n] != runs[0].get(n)]
        check(not diff, "%s: %d files differ from -j1 (%s)" % (os.path.basename(o), len(diff), ", ".join(diff[:3])))
