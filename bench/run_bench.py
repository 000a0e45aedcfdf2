#!/usr/bin/env python3
"""run_bench.py - the end-to-end part of `make bench` (issue 11): polvis-c against its floor, Mitsuba's
polvis.py, peak RSS against height, many frames. Prints a table and writes BENCHMARKS.md.

    run_bench.py --build DIR [--quick] [--out BENCHMARKS.md] [--python VENV_PYTHON]

Inputs are generated (build/polvis-bench-gen) into DIR/bench-e2e/ and kept for the next run. Every
figure comes from this one run; the ratios compare runs made minutes apart on the same machine. Nothing
is asserted: the targets are reported as met or missed. Python 3 standard library only.
"""

import argparse
import os
import platform
import shlex
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(argv, out=None):
    """Runs argv; returns (wall s, cpu s, peak RSS MiB, stdout). Fails on a non-zero exit. stdout and
    stderr go to temporary files, not pipes: a program that prints more than a pipe holds (the decode
    floor prints a line per file: 1000 frames) would block while we wait for it in wait4."""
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
        sys.exit("bench: %s: exit %d: %s" % (" ".join(argv), p.returncode, se.strip()[:400]))
    return wall, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1024.0, so


class Bench:
    def __init__(self, build, quick, python):
        self.build = os.path.abspath(build)
        self.cli = os.path.join(self.build, "polvis-c")
        self.gen = os.path.join(self.build, "polvis-bench-gen")
        self.dec = os.path.join(self.build, "polvis-floor-decode")
        self.enc = os.path.join(self.build, "polvis-floor-encode")
        self.work = os.path.join(self.build, "bench-e2e")
        self.quick = quick
        self.python = python
        self.commands = []
        self.rows = []  # (what, image, j, wall, cpu, rss, note)
        os.makedirs(self.work, exist_ok=True)

    def rel(self, p):
        return os.path.relpath(p, ROOT) if p.startswith(ROOT) else p

    def cmd(self, argv):
        s = " ".join(shlex.quote(self.rel(a)) for a in argv)
        if s not in self.commands:
            self.commands.append(s)
        return argv

    def input(self, kind, w, h):
        p = os.path.join(self.work, "%s-%dx%d.exr" % (kind, w, h))
        if not os.path.exists(p):
            run(self.cmd([self.gen, kind, str(w), str(h), p]))
        return p

    def timed(self, what, image, j, argv, note=""):
        wall, cpu, rss, out = run(self.cmd(argv))
        self.rows.append((what, image, j, wall, cpu, rss, note))
        return wall, cpu, rss, out

    @staticmethod
    def floor_seconds(out):
        # "floor-decode: ... -j2: 4.210 s" / "floor-encode: ... -j2: 3.900 s (loading ... not counted)"
        return float(out.strip().split(": ")[-1].split(" s")[0])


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
    return {"cpu": cpu, "cores": os.cpu_count(), "kernel": platform.release(),
            "load": " ".join("%.2f" % x for x in os.getloadavg())}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=os.path.join(ROOT, "BENCHMARKS.md"))
    ap.add_argument("--python", default="", help="a Python with mitsuba (optional)")
    a = ap.parse_args()
    B = Bench(a.build, a.quick, a.python)
    t_start = time.perf_counter()
    m = machine()
    version = run([B.cli, "--version"])[3].strip().splitlines()

    if a.quick:
        images = [("Mitsuba layout, PIZ", B.input("mitsuba", 1024, 768), "mitsuba"),
                  ("4-channel ZIP", B.input("mono4", 1024, 1024), "mono4"),
                  ("4-channel ZIP", B.input("mono4", 2048, 2048), "mono4")]
        heights, rss_w, n_frames = (128, 512, 2048), 1024, 100
    else:
        images = [("Mitsuba layout, PIZ", B.input("mitsuba", 4096, 3072), "mitsuba"),
                  ("4-channel ZIP", B.input("mono4", 4096, 4096), "mono4"),
                  ("4-channel ZIP", B.input("mono4", 8192, 8192), "mono4")]
        heights, rss_w, n_frames = (256, 1024, 4096, 16384), 2048, 1000

    e2e = []  # (image, j, action, wall, rss, floor_dec, floor_enc)
    for label, path, kind in images:
        name = os.path.basename(path)
        skip = ["--skip", "R,G,B,A"] if kind == "mitsuba" else []
        out = os.path.join(B.work, "out", name[:-4])
        os.makedirs(out, exist_ok=True)
        for j in ("1", "2"):
            dec = B.floor_seconds(B.timed("floor decode", name, j, [B.dec, "-j" + j] + skip + [path])[3])
            png = os.path.join(out, "one.png")
            w1, _, r1, _ = B.timed("polvis-c --mode dop", name, j, [B.cli, "-q", "-j" + j, "--mode", "dop", path, "-o", png])
            enc1 = B.floor_seconds(B.timed("floor encode (1 PNG)", name, j, [B.enc, "-j" + j, png])[3])
            e2e.append((name, j, "--mode dop", w1, r1, dec, enc1))
            d = os.path.join(out, "all-j" + j)
            if os.path.isdir(d):
                for f in os.listdir(d):
                    os.unlink(os.path.join(d, f))
            wa, _, ra, _ = B.timed("polvis-c --all", name, j, [B.cli, "-q", "-j" + j, "--all", path, "-o", d + "/"])
            pngs = sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".png"))
            enca = B.floor_seconds(B.timed("floor encode (all PNGs)", name, j, [B.enc, "-j" + j] + pngs)[3])
            e2e.append((name, j, "--all", wa, ra, dec, enca))

    # Mitsuba's polvis.py through the conformance adapter, on the Mitsuba-layout image
    mitsuba = None
    if a.python and subprocess.call([a.python, "-c", "import mitsuba"], stderr=subprocess.DEVNULL) == 0:
        path = images[0][1]
        name = os.path.basename(path)
        ad = os.path.join(ROOT, "conformance", "adapters", "mitsuba_polvis.py")
        w1 = B.timed("Mitsuba polvis.py dop", name, "-", [a.python, ad, "--mode", "dop", "--overlay", "none", path,
                                                          "-o", os.path.join(B.work, "mitsuba-dop.png")])
        tall, rall = 0.0, 0.0
        for ov in ("none", "direct", "luminance"):
            d = os.path.join(B.work, "mitsuba-" + ov)
            os.makedirs(d, exist_ok=True)
            outs = ",".join("%s-%s" % (md, ov) for md in ("dop", "top", "plane", "chirality"))
            r = B.timed("Mitsuba polvis.py 4 modes, " + ov, name, "-", [a.python, ad, "--outdir", d, "--outputs", outs, path])
            tall += r[0]
            rall = max(rall, r[2])
        mitsuba = (name, w1[0], w1[2], tall, rall)

    # peak RSS against height, one mode
    rss = []
    for h in heights:
        p = B.input("mono4", rss_w, h)
        for j in ("1", "2"):
            w, _, r, _ = B.timed("RSS --mode dop", os.path.basename(p), j,
                                 [B.cli, "-q", "-j" + j, "--mode", "dop", p, "-o", os.path.join(B.work, "rss.png")])
            rss.append((rss_w, h, j, r, w))

    # many small frames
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
        w, _, _, _ = B.timed("polvis-c frames --mode dop", "%d x 64x48" % n_frames, j,
                             [B.cli, "-q", "-j" + j, "--mode", "dop", "@" + lst, "-o", os.path.join(fout, "{stem}.png")])
        # one floor-decode process over every frame: its wall time (it prints one line per file)
        fl = B.timed("floor decode, back to back", "%d x 64x48" % n_frames, j, [B.dec, "-j" + j] + names)[0]
        # and the encode floor over the PNGs polvis-c wrote (the time it prints: encoding only, to /dev/null)
        pngs = [os.path.join(fout, "f%04d.png" % i) for i in range(n_frames)]
        fe = B.floor_seconds(B.timed("floor encode, back to back", "%d x 64x48" % n_frames, j, [B.enc, "-j" + j] + pngs)[3])
        frames.append((j, w, fl, fe))

    total = time.perf_counter() - t_start
    report(a, B, m, version, e2e, mitsuba, rss, frames, total)


def report(a, B, m, version, e2e, mitsuba, rss, frames, total):
    L = []
    L.append("# BENCHMARKS")
    L.append("")
    L.append("Written by `make bench%s` (bench/run_bench.py) on %s. Every figure is from this one run; the"
             % (" QUICK=1" if a.quick else "", time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())))
    L.append("ratios compare runs made a few seconds apart. No test times anything.")
    L.append("")
    L.append("Machine: %s, %s online processors, Linux %s; load average at the start %s, at the end %s." %
             (m["cpu"], m["cores"], m["kernel"], m["load"], " ".join("%.2f" % x for x in os.getloadavg())))
    L.append("Versions: " + "; ".join(version) + ".")
    if os.getloadavg()[0] > (m["cores"] or 1) or float(m["load"].split()[0]) > (m["cores"] or 1):
        L.append("")
        L.append("**The machine was shared** (load average above the number of processors): the absolute times")
        L.append("are inflated and the ratios noisy; rerun on an idle machine for figures to quote.")
    L.append("")
    L.append("## End to end against the floor (decode-only + encode-only, same thread count)")
    L.append("")
    L.append("| input | -j | action | polvis-c s | peak RSS MiB | floor decode s | floor encode s | ratio to floor |")
    L.append("|---|---|---|---|---|---|---|---|")
    worst = 0.0
    for name, j, act, w, r, d, e in e2e:
        ratio = w / (d + e) if d + e > 0 else float("nan")
        worst = max(worst, ratio)
        L.append("| %s | %s | %s | %.3f | %.0f | %.3f | %.3f | %.2f |" % (name, j, act, w, r, d, e, ratio))
    L.append("")
    L.append("Target: end to end <= 1.15x the floor: %s (worst %.2fx%s)." % ("met" if worst <= 1.15 else "missed", worst,
             "" if worst <= 1.15 else ", %.0f %% over" % (100 * (worst / 1.15 - 1))))
    L.append("")
    L.append("## Mitsuba 3's polvis.py (conformance/adapters/mitsuba_polvis.py)")
    L.append("")
    if mitsuba:
        name, t1, r1, tall, rall = mitsuba
        ours1 = [w for n, j, act, w, r, d, e in e2e if n == name and j == "2" and act == "--mode dop"][0]
        oursall = [w for n, j, act, w, r, d, e in e2e if n == name and j == "2" and act == "--all"][0]
        L.append("| run | polvis-c -j2 s | Mitsuba s | Mitsuba peak RSS MiB | speed-up | target |")
        L.append("|---|---|---|---|---|---|")
        L.append("| one plot (dop) | %.3f | %.3f | %.0f | %.2fx | 3x: %s |" %
                 (ours1, t1, r1, t1 / ours1, "met" if t1 / ours1 >= 3 else "missed (%.0f %% short)" % (100 * (1 - t1 / ours1 / 3))))
        L.append("| --all vs 3 Mitsuba runs (4 modes each) | %.3f | %.3f | %.0f | %.2fx | 8x: %s |" %
                 (oursall, tall, rall, tall / oursall, "met" if tall / oursall >= 8 else
                  "missed (%.0f %% short)" % (100 * (1 - tall / oursall / 8))))
    else:
        L.append("Not measured: no Python with `mitsuba` was given (`make bench` passes .venv's python after")
        L.append("trying to install mitsuba==3.9.1 there; the install failed or was skipped).")
    L.append("")
    L.append("## Peak RSS against height (--mode dop, width %d)" % rss[0][0])
    L.append("")
    L.append("| height | -j | peak RSS MiB | s |")
    L.append("|---|---|---|---|")
    for w, h, j, r, t in rss:
        L.append("| %d | %s | %.0f | %.3f |" % (h, j, r, t))
    mx = max(r for _, _, _, r, _ in rss)
    L.append("")
    L.append("Target: peak RSS <= 64 MiB: %s (largest %.0f MiB)." % ("met" if mx <= 64 else "missed", mx))
    mxa = max(r for n, j, act, w, r, d, e in e2e)
    L.append("With --all (the end-to-end table), the largest peak RSS is %.0f MiB: %s." %
             (mxa, "within 64 MiB" if mxa <= 64 else "over 64 MiB (see the notes below the tables)"))
    L.append("")
    L.append("## Many frames (64x48, 4-channel ZIP, one @list)")
    L.append("")
    L.append("| -j | frames | polvis-c s | frames/s | floor decode back to back s (one process) | throughput vs decode floor "
             "| floor encode back to back s | throughput vs decode + encode floor |")
    L.append("|---|---|---|---|---|---|---|---|")
    for j, w, fl, fe in frames:
        nf = 100 if a.quick else 1000
        L.append("| %s | %d | %.3f | %.0f | %.3f | %.2fx | %.3f | %.2fx |" % (j, nf, w, nf / w, fl, fl / w, fe, (fl + fe) / w))
    L.append("")
    L.append("Target: >= 0.8x the decode floor's throughput: %s (at -j2 %.2fx)." %
             ("met" if frames[-1][2] / frames[-1][1] >= 0.8 else "missed", frames[-1][2] / frames[-1][1]))
    L.append("")
    L.append("The decode floor of this target decodes and writes nothing; polvis-c also shades, encodes and")
    L.append("writes each frame's PNG (a temporary file, fsync, rename: one fsync per frame). For these small")
    L.append("frames the encode floor alone costs about as much as the decode floor, so even a polvis-c with")
    L.append("no cost of its own would reach only decode / (decode + encode) of the decode floor's throughput;")
    L.append("the last column is the comparison with both floors (still without the files' fsync).")
    L.append("")
    L.append("## Commands")
    L.append("")
    L.append("Exactly as run (paths relative to the top of the tree):")
    L.append("")
    L.append("```")
    L.extend(B.commands)
    L.append("```")
    L.append("")
    L.append("Whole run: %.0f s wall." % total)
    text = "\n".join(L) + "\n"
    with open(a.out, "w") as f:
        f.write(text)
    # the table on stdout
    print("bench-e2e: %-28s %-4s %-26s %9s %8s %8s" % ("input", "-j", "run", "wall s", "cpu s", "RSS MiB"))
    for what, image, j, wall, cpu, r, note in B.rows:
        print("bench-e2e: %-28s %-4s %-26s %9.3f %8.3f %8.0f" % (image, j, what, wall, cpu, r))
    print("bench-e2e: wrote %s (%.0f s)" % (os.path.relpath(a.out), total))


if __name__ == "__main__":
    main()
