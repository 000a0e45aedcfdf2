"""test_common_budget.py - the memory budget of tools/common as polvis-c applies it (issue 12):
hand-made OpenEXR headers whose plots, contact sheet or band slots would need far more than
--max-memory are refused from the header (exit 2, naming the option), and a real 2^19 x 1 image whose
contact sheet is built row by row runs within the default budget; the peak resident size of --all stays
within a bound made from the image's geometry (issue 23: no band holds every plot's rows, the sheet is
written row by row), whatever the height; and so do --mode dop and --all of a wide 16-channel PIZ render
(issue 23: OpenEXRCore's chunk buffers per decoding thread, one band decoded at a time for --all). The budget's other users have their
tests beside their rooms: camera input (test_camera.py), glyphs and spread plots (test_glyphs.py), the
PNG deflate jobs (test_png.py), many frames (test_frames.py), the option itself (test_options.py).

Expected values: the limits stated in polvis-c(1) (LIMITS) and in the messages.
"""

import os

from checks import bad_case, png_size, run_rss, sanitised
from fixtures import exr_header, hostile, mono_channels, stokes_rgb
from harness import check, test


@test("bounds-wide-zip-16-channels")
def t_bounds_wide_zip(c):
    # issue 12: a ZIP file 10^6 pixels wide with 16 channels made --all grow to 24 GB. Now the budget
    # (bands in flight x (decode + OpenEXRCore's chunk + reduced + 24 plots' rows)) is over 1 GiB:
    # exit 2 before anything is decoded, naming the option.
    p = hostile(c, "wide16.exr", exr_header(1000000, 64, stokes_rgb(["A", "Z", "foo", "zz"]), compression=3))
    err = bad_case(c, ["--all", "-j2", p], 2, needle="--max-memory", outname="outdir/")
    check("MiB" in err and "limit" in err, "message %r" % err)
    # raising the limit is what the message says: then it is the decode (of a file with no data) that fails
    rc, _, err = c.pv("--stats", "--max-memory", "64G", p)
    check(rc == 2 and "--max-memory" not in err, "with --max-memory 64G: exit %d, %s" % (rc, err.strip()[:200]))


@test("bounds-sheet-width-squared")
def t_bounds_sheet(c):
    # issue 12: a 343-byte header (2^24 x 1) made --all request 1.5 TiB for the contact sheet (a group
    # of w * factor rows per plot). Refused up front now (the PNG width limit, the budget).
    p = hostile(c, "sheet.exr", exr_header(2 ** 24, 1, [("S0", 1), ("S1", 1), ("S2", 1), ("S3", 1)]))
    check(os.path.getsize(p) < 400, "header of %d bytes" % os.path.getsize(p))
    bad_case(c, ["--all", p], 2, outname="outdir/")
    # and a real 2^19 x 1 image: the old group buffer was 1.5 GiB per plot (36 GiB for --all); the tile
    # is built row by row now, so --all runs within the default budget and writes a 512 x 1 tile.
    w = 2 ** 19
    big = c.exr("wide1", [{"w": w, "h": 1, "compression": "zip",
                           "channels": mono_channels(w, 1, lambda x, y: (1.0, 0.5 * (x % 2), 0.0, 0.0), "half")}])
    d = c.newdir("sheetok")
    c.pv_ok("-q", "--all", "-j1", big, "-o", d + "/")
    pw, ph = png_size(os.path.join(d, "wide1.dop.none.png"))  # from the IHDR (too wide to decode here)
    check(pw == w and ph == 1, "dop.none is %dx%d" % (pw, ph))
    with open(os.path.join(d, "wide1.sheet.png"), "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "no sheet PNG")


@test("bounds-stats-1000-channels")
def t_bounds_stats_channels(c):
    # issue 12: a 24 KB file with 1,000 channels made --stats request 1 TB (band slots of
    # width x channels). The budget refuses it: exit 2 naming --max-memory.
    names = [("S%d.%dnm" % (k, 400 + i), 2) for k in range(4) for i in range(250)]
    p = hostile(c, "many.exr", exr_header(2 ** 22, 16, names, compression=3))
    check(os.path.getsize(p) < 40000, "file of %d bytes" % os.path.getsize(p))
    rc, out, err = c.pv("--stats", p)
    check(rc == 2, "exit %d, want 2: %s" % (rc, err.strip()[:300]))
    check("--max-memory" in err and err.startswith("polvis-c: " + p + ": "), "message %r" % err)
    check(out == b"", "stdout %r" % out[:100])


PLOTS = 36  # the plots of --all in spec 1.2 (polvis-c(1): 47 files, 10 keys and the sheet besides)


@test("bounds-all-rss-geometry")
def t_bounds_all_rss(c):
    # issue 23: --all held each band's rows of all 27 plots and composed the contact sheet whole (22 MiB
    # for 512 x 512 tiles): 50 MiB resident for a 1024 x 1024 image at -j1, 61 MiB at -j2. The bound
    # below is made from the geometry alone: 8 MiB for the program and its libraries (3.5 MiB measured),
    # the 36 tiles of spec 1.2's --all (the longest side 512, shrunk by an integer factor), the PNG writer
    # of each of its 36 plots (a 128 KiB job of filtered rows, its output, the dictionary: 320 KiB), the
    # bands in flight (threads + 1, 16 rows of 80 bytes a pixel: the samples, the reduced records, the
    # causes, the rows of the six filter images) and 8 MiB for the rest (OpenEXRCore's chunk buffers, the
    # deflaters, the sub-band rows, the keys). Not a timing.
    if sanitised(c):
        return
    # make check runs one point of the sweep, the tall image (the tightest bound per row) at -j2 (the most
    # bands in flight); make check-full runs all four.
    gen = os.path.join(c.build, "polvis-bench-gen")
    d = c.newdir("allrss")
    points = c.sample([((1024, 1024), 1), ((1024, 1024), 2), ((1024, 4096), 1), ((1024, 4096), 2)], keep=(3,))
    for w, h in sorted(set(size for size, _ in points)):
        p = os.path.join(d, "m%dx%d.exr" % (w, h))
        rc, _, err = c.run([gen, "mono4", str(w), str(h), p])
        check(rc == 0, "polvis-bench-gen: %s" % err.strip()[:200])
        factor = max(-(-w // 512), -(-h // 512))
        tiles = PLOTS * -(-w // factor) * -(-h // factor) * 3
        for j in [j for size, j in points if size == (w, h)]:
            bound = (8 << 20) + tiles + PLOTS * (320 << 10) + (j + 1) * w * 16 * 80 + (8 << 20)
            rc, err, rss = run_rss(c, ["-q", "-j%d" % j, "--all", p, "-o", os.path.join(d, "o%d-%d-%d" % (w, h, j)) + "/"])
            check(rc == 0, "--all %dx%d -j%d: exit %d (%s)" % (w, h, j, rc, err.strip()[:200]))
            check(rss <= bound, "--all %dx%d -j%d: %.1f MiB resident, over the bound of %.1f MiB from the geometry"
                  % (w, h, j, rss / 2 ** 20, bound / 2 ** 20))


@test("bounds-piz-16-channels-rss")
def t_bounds_piz_rss(c):
    # issue 23: a band of a 4096-wide render of 16 float channels (Mitsuba's, PIZ) unpacks to C = 8 MiB
    # (4096 x 32 lines x 64 bytes). OpenEXRCore's decode of one takes its packed chunk and the PIZ scratch
    # (each at most C, and 1 MiB of Huffman and wavelet tables); polvis-c decompresses it straight into a
    # band buffer (C) that serves the next band once reduced: one per thread. Bounds from the geometry:
    # --mode dop (two threads decoding): 8 MiB for the program + 2 x (3C + 1 MiB) + 4 MiB for the rest
    # (the plot rows of three bands, the PNG) = 62 MiB; 70 MiB before (a pipeline's own unpacked buffer
    # and a copy, a band buffer per band in flight). --all (one band decoded at a time when the plots
    # outweigh the decode): 8 + 2C (band buffers) + (2C + 1) + 3 bands of 45 bytes a pixel (reduced
    # records, causes, the six filter images' rows) + 36 PNG writers of 320 KiB + 8 MiB for the rest
    # (the tiles, sub-band rows, keys) = 77 MiB; 96 MiB before. Not a timing.
    if sanitised(c):
        return
    gen = os.path.join(c.build, "polvis-bench-gen")
    d = c.newdir("pizrss")
    p = os.path.join(d, "render.exr")
    rc, _, err = c.run([gen, "mitsuba", "4096", "128", p])
    check(rc == 0, "polvis-bench-gen: %s" % err.strip()[:200])
    C = 4096 * 32 * 64
    band = 4096 * 32 * 45
    for args, bound in ((["--mode", "dop"], (8 << 20) + 2 * (3 * C + (1 << 20)) + (4 << 20)),
                        (["--all"], (8 << 20) + 2 * C + (2 * C + (1 << 20)) + 3 * band + PLOTS * (320 << 10) + (8 << 20))):
        out = os.path.join(d, "dop.png") if args[0] == "--mode" else os.path.join(d, "all") + "/"
        rc, err, rss = run_rss(c, ["-q", "-j2"] + args + [p, "-o", out])
        check(rc == 0, "%s -j2: exit %d (%s)" % (args[0], rc, err.strip()[:200]))
        check(rss <= bound, "%s -j2: %.1f MiB resident, over the bound of %.1f MiB from the geometry"
              % (args[0], rss / 2 ** 20, bound / 2 ** 20))
