"""test_stats_info.py - the end-to-end tests of --info (cli/info.c) and --stats (cli/stats.c): the
parts and channels listed, the sanity cause counts in JSON (in the order of spec D.5), valid JSON for a
file name that is not UTF-8, the S0-only warning line, `--stats --mode` without -o (the statistics alone),
and --info's names escaped (no control byte from a hostile file reaches the terminal).

Expected values: the sanity causes of expected.py (the spec's worked_examples.py, R12); the text of
spec D.5.
"""

import json
import os
import shutil
import subprocess

import expected as ex
from checks import find_counts
from fixtures import good_mono
from harness import Fail, check, test


@test("info-and-stats")
def t_info_stats(c):
    vecs = [(1.0, 0.0, 0.0, 0.0), (1.0, 2.0, 0.0, 0.0), (0.0, 0.5, 0.0, 0.0), (-1.0, 0.0, 0.0, 0.0),
            (1.0, float("nan"), 0.0, 0.0), (1.0, 0.5, 0.5, 0.0)]
    w, h = len(vecs), 3
    pix = [vecs[x] for y in range(h) for x in range(w)]
    exr = c.exr("stats", [{"w": w, "h": h, "origin": (5, 7), "channels": [("S%d" % k, "float", [p[k] for p in pix]) for k in range(4)]}])
    out, _ = c.pv_ok("--info", exr)
    text = out.decode()
    for needle in ("S0", "S3", str(w), str(h)):
        check(needle in text, "--info does not mention %r:\n%s" % (needle, text[:400]))
    out, _ = c.pv_ok("--stats", exr)
    try:
        doc = json.loads(out.decode())
    except ValueError as e:
        raise Fail("--stats is not JSON (%s): %r" % (e, out[:200]))
    counts = find_counts(doc)
    check(counts is not None, "--stats has no object with the keys %s: %s" % (ex.CAUSE_NAMES, out.decode()[:300]))
    check(sum(counts) == w * h, "counts %s do not add up to %d" % (counts, w * h))
    want = ex.cause_counts([[p] for p in pix])
    check(counts == want, "counts %s, expected %s" % (counts, want))


@test("stats-json-non-utf8-file-name")
def t_stats_non_utf8(c):
    """--stats writes valid JSON (UTF-8) even for a file name that is not UTF-8: the stray byte 0xE9
    becomes U+FFFD, the well-formed "\u00e9" (C3 A9) stays."""
    d = c.newdir("utf8")
    name = os.path.join(os.fsencode(d), b"caf\xe9-\xc3\xa9.exr")
    shutil.copy(good_mono(c), name)
    p = subprocess.run([c.polvis, "--stats", name], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       timeout=60)
    check(p.returncode == 0, "exit %d: %s" % (p.returncode, p.stderr[:200]))
    doc = json.loads(p.stdout.decode("utf-8"))  # raises on invalid UTF-8
    check(doc["file"].endswith("caf\ufffd-\u00e9.exr"), "file field %r" % doc["file"][-20:])


@test("errata-counts-and-s0-only-warning")
def t_errata_reports(c):
    """Spec D.5: the "sanity" object of --stats in cause order, and the S0-only warning line."""
    vecs = [(1.0, 0.0, 0.0, 0.0), (1.0, 2.0, 0.0, 0.0), (0.0, 0.5, 0.0, 0.0), (-1.0, 0.0, 0.0, 0.0),
            (1.0, float("nan"), 0.0, 0.0), (1.0, 0.5, 0.0, 0.0)]
    exr = c.exr("errata-counts", [{"w": 6, "h": 1, "channels": [("S%d" % k, "float", [v[k] for v in vecs]) for k in range(4)]}])
    d = c.newdir("cnt")
    out, _ = c.pv_ok("--stats", "--mode", "plane", exr, "-o", os.path.join(d, "p.png"))
    doc = json.loads(out.decode(), object_pairs_hook=lambda kv: kv)
    san = dict(doc)["sanity"]
    # causes of 10.1: clean, DOP (DOP 2), ZERO, NEGATIVE, NONFINITE, clean
    check(san == [("clean", 2), ("dop", 1), ("s0-zero", 1), ("s0-negative", 1), ("nonfinite", 1)],
          "sanity counts %r" % (san,))
    s0only = c.exr("errata-s0only", [{"w": 2, "h": 1, "channels": [("S0", "float", [0.5, 0.5])]}])
    _, err = c.pv_ok("--mode", "dop", s0only, "-o", os.path.join(d, "s.png"))
    want = "polvis-c: %s: warning: the layer has S0 only (no S1, S2, S3): every pixel reads as unpolarised" % s0only
    check(err.strip() == want, "stderr %r, want %r" % (err.strip(), want))
    out, _ = c.pv_ok("--info", s0only)
    check("warnings: S0 only (no S1, S2, S3): every pixel reads as unpolarised" in out.decode(), "--info: %r" % out[-300:])


@test("stats-mode-without-output")
def t_stats_mode_no_output(c):
    """README Quick start: `--stats --mode sanity FILE` without -o prints the JSON of --stats alone (the same
    bytes: the statistics do not depend on the mode) and writes no file; --mode without -o or --stats is
    still a usage error (exit 1)."""
    exr = good_mono(c)
    d = c.newdir("stats-mode")
    alone, _ = c.pv_ok("--stats", exr, cwd=d)
    for mode in ("sanity", "dop", "plane"):
        out, _ = c.pv_ok("--stats", "--mode", mode, exr, cwd=d)
        check(out == alone and json.loads(out.decode())["sanity"], "--stats --mode %s: %r" % (mode, out[:120]))
    check(os.listdir(d) == [], "--stats --mode without -o wrote %s" % os.listdir(d))
    rc, _, err = c.pv("--mode", "sanity", exr, cwd=d)
    check(rc == 1 and "--mode needs -o" in err, "--mode without -o: exit %d, %r" % (rc, err))


@test("info-escapes-names")
def t_info_escapes(c):
    """polvis-c(1) --info: the names a file holds (part, layer, channels), the handedness attribute and the
    file name are escaped as the messages are (DIAGNOSTICS): control bytes and C1 controls as \\xhh, a
    backslash doubled. Expected texts written here from that rule."""
    lay = "L\x1b[1m"
    chans = [(lay + ".S%d" % k, "float", [1.0, 0.5, 0.0, 0.0][k:k + 1] * 2) for k in range(4)]
    chans.append(("X\x1b[2Jz\u009b\\", "float", [0.0, 0.0]))
    exr = c.exr("info-escape", [{"name": "evil\x1b[31mred", "w": 2, "h": 1, "handedness": "ri\x1b]0;t\x07ght",
                                 "channels": chans}])
    d = c.newdir("info-esc")
    name = os.path.join(d, "a\x1bb.exr")
    shutil.copy(exr, name)
    out, _ = c.pv_ok("--info", name)
    check(not [b for b in out if b < 0x20 and b != 0x0a] and b"\xc2\x9b" not in out,
          "raw control bytes on stdout: %r" % out)
    text = out.decode("utf-8")
    for want in ("file: " + d + "/a\\x1bb.exr\n", 'part 0: "evil\\x1b[31mred" (selected)\n',
                 "    X\\x1b[2Jz\\xc2\\x9b\\\\: float", '  polarisationHandedness: "ri\\x1b]0;t\\x07ght"\n',
                 "  stokes: error (polarisationHandedness 'ri\\x1b]0;t\\x07ght' is neither"):
        check(want in text, "--info lacks %r:\n%s" % (want, text))
    out, _ = c.pv_ok("--info", "--handedness", "right", name)
    text = out.decode("utf-8")
    check('  stokes layer: "L\\x1b[1m"\n' in text, "--info lacks the escaped layer:\n%s" % text)
