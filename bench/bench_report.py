"""bench_report.py - BENCHMARKS.md from the figures of one run of bench/run_bench.py: the machine, the
targets of issue 23 (each met, or by how much it misses and what the run shows of why), polvis-c end
to end against its floors (with system time, page faults and peak RSS), Mitsuba's polvis.py, the camera
mosaic against polanalyser, the deflate engines, peak RSS against height, many frames, and every
command as run. Python 3 standard library only; imported by run_bench.py."""

import os
import time

RSS_LIMIT = 64.0  # MiB, every row (issue 23)


def pick(e2e, name, j, act):
    for row in e2e:
        if row[0] == name and row[1] == j and row[2] == act:
            return row
    return None


def verdict(ok, miss):
    return "met" if ok else "missed (%s)" % miss


def table_cells(line):
    """The cells of a Markdown table row, "| a | b |" -> ["a", "b"] (the tables the bench's programs print)."""
    return [c.strip() for c in line.strip().strip("|").split("|")]


def isal_speed(deflate):
    """ISA-L level 1's MB/s in the deflate engines' table ("| ISA-L igzip | 1 | 568 | ..."), or None."""
    for line in (deflate or "").splitlines():
        cells = table_cells(line)
        if len(cells) > 2 and cells[0] == "ISA-L igzip" and cells[1] == "1":
            return float(cells[2])
    return None


def spread(rounds, num, den):
    """The ratio num/den of each interleaved round (their indices in the round's tuple) and the median, as
    text: the least of each program is the figure of the verdict; these show how far the VM's drift moves it."""
    rs = sorted(x[num] / x[den] for x in rounds)
    mid = rs[len(rs) // 2] if len(rs) % 2 else (rs[len(rs) // 2 - 1] + rs[len(rs) // 2]) / 2
    return "per round %s, median %.2fx" % (", ".join("%.2f" % (x[num] / x[den]) for x in rounds), mid)


def targets(a, B, e2e, mitsuba, camera, deflate, rss):
    """The rows of issue 23's target list: (target, measured, verdict)."""
    T = []
    name = e2e[0][0]
    dop, all_ = pick(e2e, name, "2", "--mode dop"), pick(e2e, name, "2", "--all")
    if mitsuba:
        sp = mitsuba["one"].wall / dop[3].wall
        T.append(("dop of %s, -j2: >= 3x Mitsuba polvis.py" % name, "%.3f s vs %.3f s: %.2fx" % (dop[3].wall, mitsuba["one"].wall, sp),
                  verdict(sp >= 3, "%.0f %% short" % (100 * (1 - sp / 3)))))
    else:
        T.append(("dop of %s, -j2: >= 3x Mitsuba polvis.py" % name, "not measured (no mitsuba)", "not measured"))
    r = dop[3].wall / dop[4]
    rounds = B.rounds[(name, "2")]
    T.append(("dop of %s, -j2: <= 1.05x the decode floor" % name, "%.3f s vs floor %.3f s: %.2fx (%s)"
              % (dop[3].wall, dop[4], r, spread(rounds, 1, 0)),
              verdict(r <= 1.05, "%.0f %% over; CPU %.2f s against the floor's %.2f s (%.0f %% more): the reduce, one "
                      "shade, one PNG (its encode floor %.3f s)" % (100 * (r / 1.05 - 1), dop[3].cpu, dop[7],
                                                                      100 * (dop[3].cpu / dop[7] - 1), dop[5]))))
    if mitsuba:
        tall = sum(x.wall for x in mitsuba["runs"])
        sp = tall / mitsuba["ours12"].wall
        T.append(("the 12 plots of Mitsuba's three runs (--outputs, -j2): >= 8x", "%.3f s vs %.3f s: %.2fx" % (mitsuba["ours12"].wall, tall, sp),
                  verdict(sp >= 8, "%.0f %% short; the decode floor alone is %.3f s, Mitsuba / floor = %.1fx"
                          % (100 * (1 - sp / 8), dop[4], tall / dop[4]))))
    else:
        T.append(("the 12 plots of Mitsuba's three runs: >= 8x", "not measured (no mitsuba)", "not measured"))
    r = all_[3].wall / dop[3].wall
    isal = isal_speed(deflate)
    T.append(("--all <= 2.5x --mode dop (%s, -j2)" % name, "%.3f s vs %.3f s: %.2fx (%s)"
              % (all_[3].wall, dop[3].wall, r, spread(rounds, 2, 1)),
              verdict(r <= 2.5, "%.0f %% over; --all's CPU %.1f s against dop's %.1f s: 36 plots shaded, filtered, "
                      "deflated (the encode floor of its PNGs alone: %.3f s at -j2, %.2fx dop; ISA-L level 1 did %s MB/s on "
                      "these plots, below)" % (100 * (r / 2.5 - 1), all_[3].cpu, dop[3].cpu, all_[5], all_[5] / dop[3].wall,
                                               "%.0f" % isal if isal else "?"))))
    camera_targets(T, camera)
    worst = max([row[3].rss for row in e2e] + [camera["ours"].rss, camera["all"].rss] + [row[4] for row in rss]
                + ([mitsuba["ours12"].rss] if mitsuba else []))
    floor_rss = max(row[6] for row in e2e)
    T.append(("peak RSS <= 64 MiB in every row", "largest %.0f MiB (decode floors up to %.0f MiB)" % (worst, floor_rss),
              verdict(worst <= RSS_LIMIT, "by %.0f MiB: see the RSS column; OpenEXRCore's PIZ chunk buffers of the 16-channel "
                      "render take about a quarter of the decode floor's RSS per decoding thread" % (worst - RSS_LIMIT))))
    return T


def camera_targets(T, camera):
    what = "the %dx%d mosaic -> dop PNG" % (camera["w"], camera["h"])
    ours = camera["ours"]
    if "peer" in camera:
        sp = camera["peer"].wall / ours.wall
        T.append(("%s: >= 3x polanalyser's pipeline (processes)" % what, "%.3f s vs %.3f s: %.2fx" % (ours.wall, camera["peer"].wall, sp),
                  verdict(sp >= 3, "%.0f %% short" % (100 * (1 - sp / 3)))))
        r = ours.wall / camera["floor"]
        T.append(("%s: <= 1.2x polanalyser's PNG decode + encode" % what, "%.3f s vs %.3f s: %.2fx" % (ours.wall, camera["floor"], r),
                  verdict(r <= 1.2, "%.0f %% over" % (100 * (r / 1.2 - 1)))))
    else:
        T.append(("%s: >= 3x polanalyser, <= 1.2x its PNG floor" % what, "not measured (no polanalyser)", "not measured"))
    if "lib_mpx" in camera:
        T.append(("library camera path, 2 threads: >= 150 Mpixel/s (make bench-lib)",
                  "%.1f Mpixel/s of thread CPU time, %.1f of wall time" % (camera["lib_mpx"], camera["lib_mpx_wall"]),
                  verdict(camera["lib_mpx_wall"] >= 150, "%.0f %% short in wall time (libpolvis/bench/polvis_bench_camera.c)"
                          % (100 * (1 - camera["lib_mpx_wall"] / 150)))))


def header(a, m, version):
    L = ["# BENCHMARKS", "",
         "Written by `make bench%s` (bench/run_bench.py) on %s. Every figure is from this one run, the peers'"
         % (" QUICK=1" if a.quick else "", time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())),
         "too; the ratios compare runs made a few seconds apart. No test times anything.", "",
         "Machine: %s, %s online processors, Linux %s; load average at the start %s (after %.0f s of waiting"
         " for it to fall below 0.5), at the end %s (%s right after the last run, then %.0f s of waiting)." %
         (m["cpu"], m["cores"], m["kernel"], m["load"], m["start_wait"], m["end"], m["end_raw"], m["end_wait"]),
         "Versions: " + "; ".join(version) + "."]
    if float(m["end"].split()[0]) >= 0.5 or float(m["load"].split()[0]) >= 0.5:  # idle: below 0.5 (issue 23)
        L += ["", "**The machine was not idle** (load average not below 0.5 at the start or the end): the absolute times",
              "are inflated and the ratios noisy; rerun on an idle machine for figures to quote."]
    if a.quick:
        L += ["", "QUICK=1: smaller inputs than the targets name (1024x768 render, 1224x1024 mosaic); the verdicts",
              "below apply to these sizes only."]
    return L


def e2e_table(e2e, reps):
    L = ["", "## End to end against the floor (decode-only + encode-only, same thread count)", "",
         "The Mitsuba layout's floor decode, `--mode dop` and `--all` (the rows the targets compare) are the "
         "least of %d interleaved rounds; every other row is one run." % reps, "",
         "| input | -j | action | polvis-c s | CPU s | system s | page faults (minor/major) | peak RSS MiB | floor decode s (RSS MiB) "
         "| floor encode s | ratio to floor |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    worst = 0.0
    for name, j, act, r, d, e, frss, _ in e2e:
        ratio = r.wall / (d + e) if d + e > 0 else float("nan")
        worst = max(worst, ratio)
        L.append("| %s | %s | %s | %.3f | %.2f | %.2f | %d/%d | %.0f | %.3f (%.0f) | %.3f | %.2f |" %
                 (name, j, act, r.wall, r.cpu, r.sys, r.minflt, r.majflt, r.rss, d, frss, e, ratio))
    L += ["", "Target (issue 11): end to end <= 1.15x the floor: %s (worst %.2fx%s)." %
          ("met" if worst <= 1.15 else "missed", worst, "" if worst <= 1.15 else ", %.0f %% over" % (100 * (worst / 1.15 - 1)))]
    return L


def peers(mitsuba, camera, deflate):
    L = ["", "## Mitsuba 3's polvis.py (conformance/adapters/mitsuba_polvis.py)", ""]
    if mitsuba:
        L += ["| run | s | system s | peak RSS MiB |", "|---|---|---|---|",
              "| Mitsuba dop | %.3f | %.2f | %.0f |" % (mitsuba["one"].wall, mitsuba["one"].sys, mitsuba["one"].rss)]
        for ov, r in zip(("none", "direct", "luminance"), mitsuba["runs"]):
            L.append("| Mitsuba 4 modes, %s | %.3f | %.2f | %.0f |" % (ov, r.wall, r.sys, r.rss))
        o = mitsuba["ours12"]
        L.append("| polvis-c -j2 --outputs (the same 12 plots) | %.3f | %.2f | %.0f |" % (o.wall, o.sys, o.rss))
    else:
        L += ["Not measured: no Python with `mitsuba` was given (`make bench` passes .venv's python after",
              "trying to install mitsuba==3.9.1 there; the install failed or was skipped)."]
    L += ["", "## Camera mosaic (%s, 12-bit sony-mono) to a DOP PNG" % camera["name"], "",
          "| run | s | system s | peak RSS MiB |", "|---|---|---|---|"]
    o = camera["ours"]
    L.append("| polvis-c -j2 --camera sony-mono --bits 12 --mode dop | %.3f | %.2f | %.0f |" % (o.wall, o.sys, o.rss))
    o = camera["all"]
    L.append("| polvis-c -j2 --camera sony-mono --bits 12 --all (every plot, for its RSS) | %.3f | %.2f | %.0f |"
             % (o.wall, o.sys, o.rss))
    if "peer" in camera:
        p = camera["peer"]
        L.append("| polanalyser + OpenCV: read, demosaic, Stokes, DoLP, write | %.3f | %.2f | %.0f |" % (p.wall, p.sys, p.rss))
        L.append("| OpenCV's PNG decode of the mosaic + encode of the plot (in the process) | %.3f | | |" % camera["floor"])
    else:
        L.append("| polanalyser | not measured (build/polanalyser-venv did not install) | | |")
    if "lib_line" in camera:
        L += ["", "`make bench-lib`'s camera path (build/polvis_bench_camera):", ""] + camera["lib_line"].splitlines()
    L += ["", "## Deflate engines on four of polvis-c's plots (build/polvis-bench-deflate)", ""]
    L += deflate.strip().splitlines() if deflate else ["Not measured (build/polvis-bench-deflate missing)."]
    return L


def rss_frames(a, rss, frames, e2e_name):
    L = []
    for act, layout in (("--mode dop", "4-channel ZIP"), ("--all", "Mitsuba layout, PIZ")):
        rows = [row for row in rss if row[0] == act]
        L += ["", "## Peak RSS against height (%s, %s, width %d)" % (act, layout, rows[0][1]), "",
              "| height | -j | peak RSS MiB | s |", "|---|---|---|---|"]
        for _, w, h, j, r, t in rows:
            L.append("| %d | %s | %.0f | %.3f |" % (h, j, r, t))
    mx = max(row[4] for row in rss)
    L += ["", "Target: peak RSS <= 64 MiB: %s (largest %.0f MiB; --all of %s is in the end-to-end table)."
          % ("met" if mx <= RSS_LIMIT else "missed", mx, e2e_name),
          "", "## Many frames (64x48, 4-channel ZIP, one @list)", "",
          "| -j | frames | polvis-c s | frames/s | floor decode back to back s (one process) | throughput vs decode floor "
          "| floor encode back to back s | throughput vs decode + encode floor |", "|---|---|---|---|---|---|---|---|"]
    nf = 100 if a.quick else 1000
    for j, w, fl, fe in frames:
        L.append("| %s | %d | %.3f | %.0f | %.3f | %.2fx | %.3f | %.2fx |" % (j, nf, w, nf / w, fl, fl / w, fe, (fl + fe) / w))
    L += ["", "Target (issue 11): >= 0.8x the decode floor's throughput: %s (at -j2 %.2fx)." %
          ("met" if frames[-1][2] / frames[-1][1] >= 0.8 else "missed", frames[-1][2] / frames[-1][1]),
          "", "The decode floor of this target decodes and writes nothing; polvis-c also shades, encodes and writes",
          "each frame's PNG (a temporary file, fsync, rename). The last column compares with both floors."]
    return L


def write(a, B, m, version, e2e, mitsuba, camera, deflate, rss, frames, total, reps):
    L = header(a, m, version)
    L += ["", "## Targets of issue 23", "", "| target | measured | verdict |", "|---|---|---|"]
    for t, meas, v in targets(a, B, e2e, mitsuba, camera, deflate, rss):
        L.append("| %s | %s | %s |" % (t, meas, v))
    L += e2e_table(e2e, reps) + peers(mitsuba, camera, deflate) + rss_frames(a, rss, frames, e2e[0][0])
    L += ["", "## Commands", "", "Exactly as run (paths relative to the top of the tree; long lists of inputs cut):", "", "```"]
    L += B.commands + ["```", "", "Whole run: %.0f s wall." % total]
    with open(a.out, "w") as f:
        f.write("\n".join(L) + "\n")
    print("bench-e2e: %-28s %-4s %-34s %9s %8s %8s %9s %6s %8s" % ("input", "-j", "run", "wall s", "cpu s", "sys s", "minflt",
                                                                 "majflt", "RSS MiB"))
    for what, image, j, r in B.rows:
        print("bench-e2e: %-28s %-4s %-34s %9.3f %8.3f %8.3f %9d %6d %8.0f" % (image, j, what, r.wall, r.cpu, r.sys, r.minflt,
                                                                          r.majflt, r.rss))
    print("bench-e2e: wrote %s (%.0f s)" % (os.path.relpath(a.out), total))
