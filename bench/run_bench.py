#!/usr/bin/env python3
"""run_bench.py - the end-to-end part of `make bench` (issues 11 and 23): polvis-c against its floor,
Mitsuba's polvis.py, polanalyser on a camera mosaic, the deflate engines, the library's camera path,
peak RSS against height, many frames. Prints a table and writes BENCHMARKS.md (bench/bench_report.py).

    run_bench.py --build DIR [--quick] [--out BENCHMARKS.md] [--python VENV_PYTHON] [--polanalyser PYTHON]

Inputs are generated (build/polvis-bench-gen, and the mosaic PNG here) into DIR/bench-e2e/ and kept for
the next run. Every figure comes from this one run, the peers measured in it too; each run records its
wall time, CPU time, system time, page faults and peak RSS (getrusage of the child). Nothing is
asserted: the targets are reported as met or missed. Python 3 standard library only.
"""

import argparse
import collections
import os
import platform
import shlex
import struct
import subprocess
import sys
import tempfile
import time
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "tools", "common"))

import bench_report  # noqa: E402
import tool_output  # noqa: E402

Run = collections.namedtuple("Run", "wall cpu sys minflt majflt rss out")
# the 12 plots of Mitsuba's three runs (one per overlay, four modes each)
MITSUBA_12 = ",".join("%s.%s" % (m, o) for o in ("none", "direct", "luminance") for m in ("dop", "top", "plane", "chirality"))


def run(argv, out=None):
    """Runs argv; a Run (wall s, user + system s, system s, minor and major faults, peak RSS MiB, stdout).
    Fails on a non-zero exit. stdout and stderr go to temporary files, not pipes: a program that prints
    more than a pipe holds (the decode floor prints a line per file) would block while we wait in wait4."""
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe:
        t0 = time.perf_counter()
        p = subprocess.Popen(argv, stdout=fo if out is None else out, stderr=fe)
        _, status, ru = os.wait4(p.pid, 0)
        wall = time.perf_counter() - t0
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        so = fo.read().decode(errors="replace") if out is None else ""
        se = fe.read().decode(errors="replace")
    if p.returncode != 0:
        sys.exit("bench: %s: exit %d: %s" % (" ".join(argv)[:300], p.returncode, se.strip()[:400]))
    return Run(wall, ru.ru_utime + ru.ru_stime, ru.ru_stime, ru.ru_minflt, ru.ru_majflt, ru.ru_maxrss / 1024.0, so)


class Bench:
    def __init__(self, build, quick, python, polanalyser):
        self.build = os.path.abspath(build)
        self.cli = os.path.join(self.build, "polvis-c")
        self.gen = os.path.join(self.build, "polvis-bench-gen")
        self.dec = os.path.join(self.build, "polvis-floor-decode")
        self.enc = os.path.join(self.build, "polvis-floor-encode")
        self.deflate = os.path.join(self.build, "polvis-bench-deflate")
        self.camera = os.path.join(self.build, "polvis_bench_camera")
        self.work = os.path.join(self.build, "bench-e2e")
        self.quick = quick
        self.python = python
        self.polanalyser = polanalyser
        self.commands = []
        self.rows = []  # (what, image, j, Run)
        self.rounds = {}  # (image, j): per interleaved round of measure_e2e, (floor decode s, dop s, --all s)
        os.makedirs(self.work, exist_ok=True)

    def rel(self, p):
        return os.path.relpath(p, ROOT) if p.startswith(ROOT) else p

    def cmd(self, argv):
        args = [shlex.quote(self.rel(a)) for a in argv]
        if len(args) > 12:  # many inputs (the frames, --all's PNGs): the first ones and the count
            args = args[:8] + ["... (%d more)" % (len(args) - 8)]
        s = " ".join(args)
        if s not in self.commands:
            self.commands.append(s)
        return argv

    def input(self, kind, w, h):
        p = os.path.join(self.work, "%s-%dx%d.exr" % (kind, w, h))
        if not os.path.exists(p):
            run(self.cmd([self.gen, kind, str(w), str(h), p]))
        return p

    def timed(self, what, image, j, argv):
        r = run(self.cmd(argv))
        self.rows.append((what, image, j, r))
        return r

    @staticmethod
    def floor_seconds(out):
        # "floor-decode: ... -j2: 4.210 s" / "floor-encode: ... -j2: 3.900 s (loading ... not counted)"
        return float(out.strip().split(": ")[-1].split(" s")[0])

    def clean(self, d):
        os.makedirs(d, exist_ok=True)
        for f in os.listdir(d):
            os.unlink(os.path.join(d, f))
        return d


IDLE_LOAD = 0.5  # issue 23: the machine counts as idle below this 1-minute load average
SETTLE_S = 240   # the longest wait for it, at the start and at the end


def load_text(load):
    return " ".join("%.2f" % x for x in load)


def load_now():
    return load_text(os.getloadavg())


def settle(limit=SETTLE_S):
    """Waits, doing nothing, until the 1-minute load average is below IDLE_LOAD or `limit` seconds have
    passed; returns the seconds waited and the load averages of the sample that ended the wait (the
    figure BENCHMARKS.md gives: a second reading can already be the kernel's next 5-s update). The
    bench's own two-thread runs raise the load to about 1-2, which decays within a few minutes; a load
    that stays up after the wait is somebody else's."""
    t0 = time.monotonic()
    while True:
        load = os.getloadavg()
        if load[0] < IDLE_LOAD or time.monotonic() - t0 >= limit:
            return time.monotonic() - t0, load_text(load)
        time.sleep(5)


def machine():
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for ln in f:
                if ln.startswith("model name"):
                    cpu = ln.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release()}


E2E_REPS = 5  # rounds of the Mitsuba layout's floor decode, dop and --all: the targets' rows


def keep_least(best, key, run, seconds):
    """best[key] = run when it is the first of its key or its seconds(run) is less than the kept one's."""
    if key not in best or seconds(run) < seconds(best[key]):
        best[key] = run


def measure_e2e(B, images):
    """Each image at -j1 and -j2: the decode floor, --mode dop, its encode floor, --all and its encode floor.
    The Mitsuba layout, whose rows the targets of issue 23 compare, runs the decode floor, dop and --all
    E2E_REPS times in interleaved rounds and keeps the least time of each (this VM's speed drifts by tens
    of per cent within minutes; the least of a few runs is the steadiest figure of each program)."""
    e2e = []  # (image, j, action, Run, floor decode s, floor encode s, floor decode RSS MiB, floor decode CPU s)
    for label, path, kind in images:
        name = os.path.basename(path)
        skip = ["--skip", "R,G,B,A"] if kind == "mitsuba" else []
        out = os.path.join(B.work, "out", name[:-4])
        os.makedirs(out, exist_ok=True)
        png = os.path.join(out, "one.png")
        for j in ("1", "2"):
            d = os.path.join(out, "all-j" + j)
            best = {}
            for _ in range(E2E_REPS if kind == "mitsuba" else 1):
                fd = B.timed("floor decode", name, j, [B.dec, "-j" + j] + skip + [path])
                keep_least(best, "fd", fd, lambda r: B.floor_seconds(r.out))
                r1 = B.timed("polvis-c --mode dop", name, j, [B.cli, "-q", "-j" + j, "--mode", "dop", path, "-o", png])
                keep_least(best, "r1", r1, lambda r: r.wall)
                B.clean(d)
                ra = B.timed("polvis-c --all", name, j, [B.cli, "-q", "-j" + j, "--all", path, "-o", d + "/"])
                keep_least(best, "ra", ra, lambda r: r.wall)
                B.rounds.setdefault((name, j), []).append((B.floor_seconds(fd.out), r1.wall, ra.wall))
            dec = B.floor_seconds(best["fd"].out)
            enc1 = B.floor_seconds(B.timed("floor encode (1 PNG)", name, j, [B.enc, "-j" + j, png]).out)
            e2e.append((name, j, "--mode dop", best["r1"], dec, enc1, best["fd"].rss, best["fd"].cpu))
            pngs = sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".png"))
            enca = B.floor_seconds(B.timed("floor encode (all PNGs)", name, j, [B.enc, "-j" + j] + pngs).out)
            e2e.append((name, j, "--all", best["ra"], dec, enca, best["fd"].rss, best["fd"].cpu))
    return e2e


def measure_mitsuba(B, path):
    """Mitsuba's polvis.py through the conformance adapter (one plot; the three runs of 12 plots), and
    polvis-c -j2 --outputs of the same 12 plots, side by side. None without mitsuba."""
    if not B.python or subprocess.call([B.python, "-c", "import mitsuba"], stderr=subprocess.DEVNULL) != 0:
        return None
    name = os.path.basename(path)
    ad = os.path.join(ROOT, "conformance", "adapters", "mitsuba_polvis.py")
    one = B.timed("Mitsuba polvis.py dop", name, "-", [B.python, ad, "--mode", "dop", "--overlay", "none", path,
                                                       "-o", os.path.join(B.work, "mitsuba-dop.png")])
    runs = []
    for ov in ("none", "direct", "luminance"):
        d = B.clean(os.path.join(B.work, "mitsuba-" + ov))
        outs = ",".join("%s-%s" % (md, ov) for md in ("dop", "top", "plane", "chirality"))
        runs.append(B.timed("Mitsuba polvis.py 4 modes, " + ov, name, "-", [B.python, ad, "--outdir", d, "--outputs", outs, path]))
    d = B.clean(os.path.join(B.work, "out", "outputs12"))
    ours = B.timed("polvis-c --outputs (12 plots)", name, "2", [B.cli, "-q", "-j2", "--outputs", MITSUBA_12, path, "-o", d + "/"])
    return {"name": name, "one": one, "runs": runs, "ours12": ours}


def write_mosaic(path, w, h):
    """A 12-bit sony-mono mosaic (spec E.1: 90 45 / 135 0) of a smooth linear Stokes field with a little
    noise, as a 16-bit greyscale PNG (codes 0..4095)."""
    import math
    rows, seed = [], 12345
    cos2 = {0: 1.0, 45: 0.0, 90: -1.0, 135: 0.0}
    sin2 = {0: 0.0, 45: 1.0, 90: 0.0, 135: -1.0}
    for y in range(h):
        row = bytearray(b"\0")
        v = y / h
        for x in range(w):
            u = x / w
            a = ((90, 45), (135, 0))[y & 1][x & 1]
            s0 = 0.55 + 0.35 * math.sin(5.0 * u + 3.0 * v)
            d = 0.4 + 0.35 * math.sin(7.0 * u * v + 1.0)
            psi = 2.5 * u + 1.5 * v
            i = 0.5 * (s0 + s0 * d * (math.cos(2 * psi) * cos2[a] + math.sin(2 * psi) * sin2[a]))
            seed = (seed * 1103515245 + 12345) & 0x7fffffff
            row += struct.pack(">H", min(4000, int(64 + 3600 * i + (seed >> 24) % 16)))
        rows.append(bytes(row))
    def chunk(t, b):
        return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b) & 0xffffffff)
    data = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(b"".join(rows), 6)) + chunk(b"IEND", b""))
    tool_output.write_atomic(path, data, sync=False)


def measure_camera(B, w, h):
    """The mosaic to a DOP PNG: polvis-c -j2 and polanalyser's pipeline as processes, polanalyser's PNG
    decode + encode floor; the library's camera path (polvis_bench_camera, 2 threads)."""
    mos = os.path.join(B.work, "mosaic-%dx%d.png" % (w, h))
    if not os.path.exists(mos):
        write_mosaic(mos, w, h)
    res = {"w": w, "h": h, "name": os.path.basename(mos)}
    out = os.path.join(B.work, "out", "mosaic-dop.png")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    res["ours"] = B.timed("polvis-c camera --mode dop", res["name"], "2",
                          [B.cli, "-q", "-j2", "--camera", "sony-mono", "--bits", "12", "--mode", "dop", mos, "-o", out])
    d = B.clean(os.path.join(B.work, "out", "mosaic-all"))  # every plot of the mosaic: its peak RSS (issue 23, item 3)
    res["all"] = B.timed("polvis-c camera --all", res["name"], "2",
                         [B.cli, "-q", "-j2", "--camera", "sony-mono", "--bits", "12", "--all", mos, "-o", d + "/"])
    if B.polanalyser:
        pd = os.path.join(HERE, "polanalyser_dop.py")
        res["peer"] = B.timed("polanalyser + OpenCV DoLP", res["name"], "-",
                              [B.polanalyser, pd, mos, os.path.join(B.work, "out", "mosaic-dolp.png"), "12"])
        fl = B.timed("polanalyser PNG decode + encode", res["name"], "-", [B.polanalyser, pd, "--floor", mos, out])
        res["floor"] = B.floor_seconds(fl.out)
    if os.path.exists(B.camera):
        r = B.timed("library camera path", "%dx%d" % (w, h), "2", [B.camera, str(w), str(h), "3" if B.quick else "5"])
        res["lib_line"] = r.out.strip()
        res["lib_mpx"], res["lib_mpx_wall"] = camera_row(r.out, 2)
    return res


def camera_row(out, threads):
    """Mpixel/s from thread CPU time and from wall time in polvis_bench_camera's row of that many threads
    ("| T | cpu s | Mpixel/s (CPU) | wall s | Mpixel/s (wall) | target |")."""
    for line in out.splitlines():
        cells = bench_report.table_cells(line)
        if len(cells) == 6 and cells[0] == str(threads):
            return float(cells[2]), float(cells[4])
    raise SystemExit("bench: polvis_bench_camera printed no row for %d threads" % threads)


def measure_deflate(B, plots_dir, stem):
    """The deflate engines on four plots polvis-c wrote (dop.direct, plane.luminance, s1.none, intensity)."""
    if not os.path.exists(B.deflate):
        return None
    pngs = [os.path.join(plots_dir, "%s.%s.png" % (stem, n)) for n in ("dop.direct", "plane.luminance", "s1.none", "intensity")]
    return B.timed("deflate engines", stem, "1", [B.deflate] + pngs).out


def measure_rss(B, heights, rss_w, all_heights, all_w):
    """Peak RSS against height: --mode dop of the 4-channel layout at rss_w; --all of the Mitsuba layout
    (16 float channels, PIZ: the largest bands) at all_w, which issue 23 bounds at width 4096 and any
    height. Rows (action, width, height, -j, RSS MiB, wall s)."""
    rss = []
    for act, kind, w, hs in (("--mode dop", "mono4", rss_w, heights), ("--all", "mitsuba", all_w, all_heights)):
        for h in hs:
            p = B.input(kind, w, h)
            for j in ("1", "2"):
                out = os.path.join(B.work, "rss.png") if act != "--all" else B.clean(os.path.join(B.work, "rss-all")) + "/"
                r = B.timed("RSS " + act, os.path.basename(p), j, [B.cli, "-q", "-j" + j] + act.split() + [p, "-o", out])
                rss.append((act, w, h, j, r.rss, r.wall))
            if act == "--all":
                os.unlink(p)  # 1.4 GB at 4096 x 8192: not kept for the next run
    return rss


def measure_frames(B, n_frames):
    small = B.input("mono4", 64, 48)
    fdir = os.path.join(B.work, "frames")
    os.makedirs(fdir, exist_ok=True)
    names = []
    for i in range(n_frames):
        f = os.path.join(fdir, "f%04d.exr" % i)
        if not os.path.exists(f):
            os.link(small, f)
        names.append(f)
    lst = os.path.join(B.work, "frames.txt")
    with open(lst, "w") as f:
        f.write("\n".join(names) + "\n")
    fout = os.path.join(B.work, "frames-out")
    os.makedirs(fout, exist_ok=True)
    frames = []
    for j in ("1", "2"):
        w = B.timed("polvis-c frames --mode dop", "%d x 64x48" % n_frames, j,
                    [B.cli, "-q", "-j" + j, "--mode", "dop", "@" + lst, "-o", os.path.join(fout, "{stem}.png")]).wall
        # one floor-decode process over every frame: its wall time (it prints one line per file)
        fl = B.timed("floor decode, back to back", "%d x 64x48" % n_frames, j, [B.dec, "-j" + j] + names).wall
        # and the encode floor over the PNGs polvis-c wrote (the time it prints: encoding only, to /dev/null)
        pngs = [os.path.join(fout, "f%04d.png" % i) for i in range(n_frames)]
        fe = B.floor_seconds(B.timed("floor encode, back to back", "%d x 64x48" % n_frames, j, [B.enc, "-j" + j] + pngs).out)
        frames.append((j, w, fl, fe))
    return frames


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "BENCHMARKS.md"))
    ap.add_argument("--python", default="", help="a Python with mitsuba (optional)")
    ap.add_argument("--polanalyser", default="", help="a Python with polanalyser and OpenCV (optional)")
    a = ap.parse_args()
    B = Bench(a.build, a.quick, a.python, a.polanalyser)
    t_start = time.perf_counter()
    version = run([B.cli, "--version"]).out.strip().splitlines()
    if a.quick:
        images = [("Mitsuba layout, PIZ", B.input("mitsuba", 1024, 768), "mitsuba"),
                  ("4-channel ZIP", B.input("mono4", 1024, 1024), "mono4"),
                  ("4-channel ZIP", B.input("mono4", 2048, 2048), "mono4")]
        heights, rss_w, n_frames, mosaic = (128, 512, 2048), 1024, 100, (1224, 1024)
        all_heights, all_w = (128, 2048), 1024
    else:
        images = [("Mitsuba layout, PIZ", B.input("mitsuba", 4096, 3072), "mitsuba"),
                  ("4-channel ZIP", B.input("mono4", 4096, 4096), "mono4"),
                  ("4-channel ZIP", B.input("mono4", 8192, 8192), "mono4")]
        heights, rss_w, n_frames, mosaic = (256, 1024, 4096, 16384), 2048, 1000, (2448, 2048)
        all_heights, all_w = (256, 8192), 4096
    waited, load = settle()  # after making the inputs: the first runs start on a machine at rest
    m = machine()
    m["start_wait"], m["load"] = waited, load
    print("load average at the start: %s (after %.0f s of waiting)" % (m["load"], waited), flush=True)
    e2e = measure_e2e(B, images)
    mitsuba = measure_mitsuba(B, images[0][1])
    camera = measure_camera(B, *mosaic)
    first = os.path.basename(images[0][1])[:-4]
    deflate = measure_deflate(B, os.path.join(B.work, "out", first, "all-j2"), first)
    rss = measure_rss(B, heights, rss_w, all_heights, all_w)
    frames = measure_frames(B, n_frames)
    m["end_raw"] = load_now()
    m["end_wait"], m["end"] = settle()
    total = time.perf_counter() - t_start
    bench_report.write(a, B, m, version, e2e, mitsuba, camera, deflate, rss, frames, total, E2E_REPS)


if __name__ == "__main__":
    main()
