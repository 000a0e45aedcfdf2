#!/usr/bin/env python3
"""make_corpus.py - builds the polvis conformance corpus (conformance/cases/).

Python 3 standard library only; deterministic (every pseudo-random value comes from a seeded
random.Random). For each case it computes the Stokes planes, writes an exrgen manifest plus
little-endian float64 raw files and calls build/exrgen to write input.exr. With a reference CLI it
then writes the expected PNG of every mode x composition and case.json (parameters, tolerance,
sha256 of every file), the level lists and the case table of conformance/README.md.

    make_corpus.py inputs   --exrgen EXRGEN --out DIR [--cases ID,...]
        write DIR/<id>/input.exr (nothing else)
    make_corpus.py build    --exrgen EXRGEN --cli POLVIS_C --corpus CONFDIR [--cases ID,...]
        regenerate inputs, expected PNGs, case.json, levels/*.txt and the README table
    make_corpus.py check    --exrgen EXRGEN --corpus CONFDIR
        regenerate every input.exr into a temp dir and check it is bit-identical to the committed
        one, and check every file's sha256 against case.json (exit 1 on any difference)
    make_corpus.py list     print the case ids (core ones marked)

Cases of spec 1.1 (level ext, `ext_case`) carry "spec": "1.1" and a list of outputs named by the mode
tokens of spec 13.4 (`polariser.linear.45`, `s2.raw`, ...); `build` and `check` handle both kinds, write
levels/core.txt, full.txt (the 1.0 modes) and ext.txt, and print/verify one corpus digest per spec version
(spec 13.3): the 1.0 digest covers only the "spec": "1.0" cases, so adding 1.1 cases never changes it.

Every value is checked against the decision thresholds of the sanity check (spec R12) after rounding
to its storage type: it must stay >= 1e-6 (relative) away from them (spec R15), except on the cases'
declared exact threshold values.
"""

import argparse
import cmath
import hashlib
import json
import math
import os
import random
import re
import shlex
import shutil
import struct
import subprocess
import sys
import tempfile

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SPEC_FILE = os.path.join(REPO, "spec", "polvis-spec.md")
HEADER_FILE = os.path.join(REPO, "include", "polvis.h")


def spec_version():
    """The version the specification states in its title block ("**Specification, version 1.0**")."""
    m = re.search(r"\*\*Specification, version (\d+\.\d+)\*\*", open(SPEC_FILE, encoding="utf-8").read())
    if not m:
        sys.exit("make_corpus: %s states no version" % SPEC_FILE)
    return m.group(1)


SPEC_VERSION = spec_version()
# The corpus digest that spec section 13.3 records: corpus files can only change together with the spec.
# One digest per spec version (13.3): "spec 1.0 corpus digest: `...`" over the cases whose case.json says
# "spec": "1.0", and so on; a minor version adds cases and never changes an earlier version's files.
DIGEST_RE = re.compile(r"spec (\d+\.\d+) corpus digest: `([0-9a-f]{64})`")
MODES = ("dop", "top", "plane", "chirality", "sanity")
OVERLAYS = ("none", "direct", "luminance")
EPS = 1e-3
DELTA = 2.0 ** -23
REL_GAP = 1e-6
TOLERANCE = {"peak": 1, "units": "8-bit code values"}
CLI_INPUT_ERROR = 2  # polvis-c's exit status for a refused input
INF = float("inf")
NAN = float("nan")

# ---- storage rounding (to know the values exactly as stored) ----------------------------------


def to_half(v):
    if math.isnan(v) or math.isinf(v):
        return v
    if abs(v) >= 65520.0:
        return math.copysign(INF, v)
    return struct.unpack("<e", struct.pack("<e", v))[0]


def to_float(v):
    if math.isnan(v) or math.isinf(v):
        return v
    try:
        return struct.unpack("<f", struct.pack("<f", v))[0]
    except OverflowError:
        return math.copysign(INF, v)


def stored(v, typ):
    if typ == "half":
        return to_half(v)
    if typ == "float":
        return to_float(v)
    if typ == "uint":
        if not (v == int(v) and 0 <= v <= 4294967295):
            raise ValueError("uint value %r is not an integer in [0, 2^32-1]" % v)
        return float(v)
    raise ValueError(typ)


# ---- image model ------------------------------------------------------------------------------


class Part:
    """One EXR part: size, geometry, storage and a list of channels (name, type, values)."""

    def __init__(self, w, h, name=None, compression="zip", origin=None, display=None, tiles=None,
                 lineorder=None, handedness=None, chromaticities=None):
        self.w, self.h, self.name = w, h, name
        self.compression, self.origin, self.display = compression, origin, display
        self.tiles, self.lineorder = tiles, lineorder
        self.handedness, self.chromaticities = handedness, chromaticities
        self.channels = []

    def add(self, name, typ, values):
        assert len(values) == self.w * self.h, (name, len(values), self.w, self.h)
        self.channels.append((name, typ, [float(v) for v in values]))
        return self


def state(s0, dop=1.0, psi=0.0, chi=0.0):
    """Stokes vector of intensity s0, degree dop, angle psi and ellipticity chi (degrees).
    psi counter-clockwise from image right (y up); chi > 0 gives S3 > 0."""
    p = s0 * dop
    c2c = math.cos(math.radians(2 * chi))
    return (s0, p * c2c * math.cos(math.radians(2 * psi)), p * c2c * math.sin(math.radians(2 * psi)),
            p * math.sin(math.radians(2 * chi)))


def patches(states, cols, pw, ph):
    """Lays `states` out as a grid of pw x ph patches, `cols` per row; returns (w, h, planes)."""
    rows = (len(states) + cols - 1) // cols
    w, h = cols * pw, rows * ph
    planes = [[0.0] * (w * h) for _ in range(4)]
    for y in range(h):
        for x in range(w):
            i = (y // ph) * cols + x // pw
            s = states[i] if i < len(states) else (0.0, 0.0, 0.0, 0.0)
            for k in range(4):
                planes[k][y * w + x] = s[k]
    return w, h, planes


def field(w, h, fn):
    """Planes of fn(x, y) -> Stokes 4-tuple over a w x h image."""
    planes = [[0.0] * (w * h) for _ in range(4)]
    for y in range(h):
        for x in range(w):
            s = fn(x, y)
            for k in range(4):
                planes[k][y * w + x] = s[k]
    return planes


def add_mono(part, planes, typ, prefix="", comps=(0, 1, 2, 3)):
    types = typ if isinstance(typ, (list, tuple)) else [typ] * 4
    for k in comps:
        part.add("%sS%d" % (prefix, k), types[k], planes[k])
    return part


def add_suffixed(part, per_channel, typ, prefix="", comps=(0, 1, 2, 3)):
    """per_channel: list of (suffix, planes)."""
    for suffix, planes in per_channel:
        for k in comps:
            part.add("%sS%d.%s" % (prefix, k, suffix), typ, planes[k])
    return part


def nm_suffix(nm):
    """The JCGT writer's spelling: std::to_string(nm) with ',' for '.', e.g. 550,000000nm."""
    return ("%.6f" % nm).replace(".", ",") + "nm"


# ---- the cases ----------------------------------------------------------------------------------

CASES = []


def case(cid, tests, core=False, exposure=1.0, reduction="mean", channel=None, band=None, layer=None,
         part=None, exposure_rule="explicit", exact=False, error=None, spec="1.0", level=None, outputs=None,
         requires=(), expected_by="polvis-c"):
    """Registers a case. `exact` documents that the case holds exactly representable edge values
    (DOP exactly 1, +-0, subnormals, ...): R15's exception. The threshold lint applies to every case.
    `error` names the spec error the input must produce (an error case: no PNG, the tool must refuse).
    `spec` is the version that introduced the case (its digest, spec 13.3); `level` "ext" and `outputs`
    (a list of (token, overlay) of spec 13.4) make a case of the 1.1 level ext. `requires` lists the
    capabilities of spec 13.5 the case needs; `expected_by` "independent" makes independent.py render the
    expected PNGs (polvis-c must agree: the per-channel sheets of 19.1, compared outside their label strips)."""
    def deco(fn):
        CASES.append({"id": cid, "tests": tests, "core": core, "build": fn, "spec": spec,
                      "level": level or ("core" if core else "full"), "outputs": outputs,
                      "parameters": {"exposure": exposure, "exposure_rule": exposure_rule,
                                     "reduction": reduction, "channel": channel, "band": band,
                                     "layer": layer, "part": part},
                      "exact": exact, "error": error, "requires": list(requires), "expected_by": expected_by})
        return fn
    return deco


# -- pure states, partial polarisation, sweeps

@case("pure-linear", "H, V, +45 and -45 degree linear states at DOP 1 (S0 = 1 and 0.5), mono half", core=True,
      exact=True)
def _():
    st = [(1, 1, 0, 0), (1, -1, 0, 0), (1, 0, 1, 0), (1, 0, -1, 0),
          (.5, .5, 0, 0), (.5, -.5, 0, 0), (.5, 0, .5, 0), (.5, 0, -.5, 0)]
    w, h, pl = patches(st, 4, 8, 8)
    return [add_mono(Part(w, h, compression="zip"), pl, "half")]


@case("pure-circular", "right (S3 > 0) and left (S3 < 0) circular states at DOP 1, mono half", core=True, exact=True)
def _():
    st = [(1, 0, 0, 1), (1, 0, 0, -1), (.25, 0, 0, .25), (.25, 0, 0, -.25)]
    w, h, pl = patches(st, 4, 8, 8)
    return [add_mono(Part(w, h), pl, "half")]


@case("elliptical", "elliptical states chi = -40..40 degrees at four angles psi, DOP 1, mono float", core=True)
def _():
    st = [state(1.0, 1.0, psi, chi) for psi in (15, 60, 105, 150)
          for chi in (-40, -30, -22.5, -10, 10, 22.5, 30, 40)]
    w, h, pl = patches(st, 8, 6, 6)
    return [add_mono(Part(w, h), pl, "float")]


@case("partial", "partial polarisation, DOP 0.05..0.99, linear (psi 30), circular and elliptical, mono float",
      core=True)
def _():
    dops = (0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99)
    st = ([state(0.8, d, 30, 0) for d in dops] + [state(0.8, d, 0, 45) for d in dops] +
          [state(0.8, d, 120, -20) for d in dops])
    w, h, pl = patches(st, 7, 6, 6)
    return [add_mono(Part(w, h), pl, "float")]


@case("sweep-dop", "DOP ramp 0..1 over 256 columns: linear psi 20, left circular, elliptical; S0 1 and 0.3")
def _():
    def fn(x, y):
        d = (x + 0.5) / 256.0
        band = y // 4
        s0 = 1.0 if band < 3 else 0.3
        return [state(s0, d, 20, 0), state(s0, d, 0, -45), state(s0, d, 70, 15), state(s0, d, 160, 30)][band]
    return [add_mono(Part(256, 16), field(256, 16, fn), "float")]


@case("sweep-angle", "angle of linear polarisation psi 0..180 over 256 columns, DOP 1 and 0.6, mono float")
def _():
    def fn(x, y):
        psi = (x + 0.5) * 180.0 / 256.0
        return state(1.0, 1.0 if y < 4 else 0.6, psi, 0)
    return [add_mono(Part(256, 8), field(256, 8, fn), "float")]


@case("sweep-ellipticity", "ellipticity chi -45..+45 over 256 columns at psi 30, DOP 1 and 0.7, mono float")
def _():
    def fn(x, y):
        chi = -45.0 + (x + 0.5) * 90.0 / 256.0
        return state(1.0, 1.0 if y < 4 else 0.7, 30, chi)
    return [add_mono(Part(256, 8), field(256, 8, fn), "float")]


# -- edge values

@case("unpolarised", "unpolarised light (S1 = S2 = S3 = 0 exactly) on an S0 ramp 0.001..8, mono half", core=True)
def _():
    def fn(x, y):
        return (0.001 * 8000.0 ** ((x + 0.5) / 64.0), 0.0, 0.0, 0.0)
    return [add_mono(Part(64, 4), field(64, 4, fn), "half")]


@case("p-zero", "S0 > 0 with P = 0 exactly (incl. -0 components): DOP 0, TOP colour 0, clean sanity", exact=True)
def _():
    st = [(1, 0, 0, 0), (0.5, -0.0, 0.0, -0.0), (2, 0, -0.0, 0), (0.25, -0.0, -0.0, -0.0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@case("s0-zero", "S0 = +0 / -0 with P = 0, P = delta/2 (clean), P = 2 delta and P = 1 (flag ZERO, cyan)",
      core=True, exact=True)
def _():
    d = DELTA
    st = [(0, 0, 0, 0), (-0.0, 0, 0, 0), (0, d / 2, 0, 0), (0, 0, 0, -d / 2),
          (0, 2 * d, 0, 0), (-0.0, 0, 2 * d, 0), (0, 0.6, 0.8, 0), (0, 0, 0, -1)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@case("s0-negative", "S0 < 0 (flag NEGATIVE, yellow; invalid in modes 1-4), small and large, with and without P",
      core=True, exact=True)
def _():
    st = [(-1, 0.5, 0, 0), (-1, 0, 0, 0), (-1e-3, 0, 1e-3, 0), (-4, 0, 0, -2),
          (-1, 2, 0, 0), (-0.5, -0.5, 0, 0), (-1e-30, 0, 0, 0), (-100, 10, 10, 10)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@case("dop-one-half", "DOP exactly 1 in half (exact Pythagorean states) and 1.0005 / 1.0015 around the "
      "sanity threshold 1 + 1e-3", core=True, exact=True)
def _():
    st = [(1, 1, 0, 0), (5, 3, 4, 0), (13, 0, 5, 12), (0.5, 0, 0, -0.5), (25, -7, 0, 24), (0.75, 0, -0.75, 0),
          (1000, 1000.5, 0, 0), (1000, 0, -1001.5, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "half")]


@case("dop-one-float", "DOP exactly 1 in float (dyadic Pythagorean states) and DOP 1 + 2^-16 (clamped, not flagged) and 1.0011 (flagged)",
      exact=True)
def _():
    st = [(1, 1, 0, 0), (5 / 16, 3 / 16, 4 / 16, 0), (65 / 64, 33 / 64, 0, 56 / 64), (1, 0, 0, 1),
          (1, 1 + 2 ** -16, 0, 0), (1, 0, 0, -(1 + 2 ** -16)), (1, 0, 1.0011, 0), (3, 0, 0, 3.0033 + 0.001)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@case("dop-gt1-one-channel", "RGB where one channel alone has DOP > 1 (flag DOP) while the mean is valid; "
      "the pixel cause is the maximum over channels (NEGATIVE beats DOP)", core=True)
def _():
    w, h = 24, 8
    r = field(w, h, lambda x, y: state(0.6, 0.5, 30, 10))
    g = field(w, h, lambda x, y: state(0.6, 0.4, 60, -10))
    b = field(w, h, lambda x, y: state(0.3, 1.2 if x < 8 else (0.9 if x < 16 else 1.2), 0, 20))
    for y in range(h):
        for x in range(16, 24):
            if y >= 4:  # S0.G < 0 next to the DOP > 1 of B: cause NEGATIVE
                g[0][y * w + x] = -0.25
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    return [part]


@case("nonfinite", "NaN and +-Inf in each component (flag NONFINITE, red; invalid), mono float", core=True,
      exact=True)
def _():
    st = [(NAN, 0, 0, 0), (1, NAN, 0, 0), (1, 0, NAN, 0), (1, 0, 0, NAN),
          (INF, 0, 0, 0), (-INF, 0, 0, 0), (1, INF, 0, 0), (1, 0, -INF, 0),
          (1, 0, 0, INF), (INF, INF, 0, 0), (NAN, NAN, NAN, NAN), (0.5, 0.25, 0, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@case("nonfinite-half", "NaN / Inf stored as half in one RGB channel only: the mean is non-finite, sanity red",
      exact=True)
def _():
    w, h = 16, 8
    good = [field(w, h, lambda x, y: state(0.5, 0.6, 45, 0)) for _ in range(3)]
    for y in range(h):
        for x in range(w):
            i = y * w + x
            if x < 4:
                good[0][0][i] = NAN
            elif x < 8:
                good[1][1][i] = INF
            elif x < 12:
                good[2][3][i] = -INF
    part = Part(w, h)
    add_suffixed(part, [("R", good[0]), ("G", good[1]), ("B", good[2])], "half")
    return [part]


@case("nonfinite-unselected", "--channel G with NaN / Inf only in the unselected R and B channels: terms of "
      "weight 0 are omitted (spec 4.5), so modes 1-4 show channel G unchanged; sanity still flags red",
      reduction="channel:G", channel="G", exact=True)
def _():
    w, h = 24, 8
    r, g, b = [field(w, h, lambda x, y: state(0.7, 0.6, 30, 20)) for _ in range(3)]
    for y in range(h):
        for x in range(w):
            i = y * w + x
            if x < 8:
                r[1][i] = NAN
            elif x < 16:
                b[0][i] = INF
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    return [part]


@case("nonfinite-xyz-grey", "XYZ with NaN / Inf in S0.X and S0.Z only: grey weight 0 terms are omitted "
      "(spec 9.1), the grey is S0.Y; the mean reduction is non-finite there (invalid); sanity red", exact=True)
def _():
    w, h = 24, 8
    x, y, z = [field(w, h, lambda i, j: state(0.6, 0.5, 75, -15)) for _ in range(3)]
    for j in range(h):
        for i in range(w):
            q = j * w + i
            if i < 8:
                x[0][q] = NAN
            elif i < 16:
                z[0][q] = -INF
    part = Part(w, h)
    add_suffixed(part, [("X", x), ("Y", y), ("Z", z)], "half")
    return [part]


@case("extreme-float", "very large (1e38, 3e38) and subnormal (1e-40, 1e-44) float values; binary64 squares",
      exact=True)
def _():
    st = [(1e38, 5e37, 0, 0), (3e38, 0, 0, 3e38), (3.4e38, 2e38, -2e38, 1e38), (1e30, 0, 0, 0),
          (1e-40, 5e-41, 0, 0), (1e-40, 0, 0, -1e-40), (1e-44, 0, 0, 0), (2e-38, 0, 1e-38, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@case("extreme-half", "half extremes: 65504 (largest), subnormals 2^-20, 2^-24 (smallest)", exact=True)
def _():
    st = [(65504, 65504, 0, 0), (65504, 0, -32752, 0), (60000, 0, 0, 30000), (2 ** -20, 2 ** -21, 0, 0),
          (2 ** -24, 0, 0, 2 ** -24), (2 ** -14, 0, 2 ** -15, 0), (2 ** -24, 0, 0, 0), (1, 0.5, 0, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "half")]


# -- layouts

def rgb_states(w, h, seed):
    rnd = random.Random(seed)
    cells = []
    for _ in range(3):
        sts = [state(rnd.uniform(0.2, 1.2), rnd.uniform(0.05, 0.95), rnd.uniform(0, 180), rnd.uniform(-44, 44))
               for _ in range(16)]
        cells.append(sts)

    def plane_for(c):
        return field(w, h, lambda x, y: cells[c][(y * 4 // h) * 4 + x * 4 // w])
    return [plane_for(0), plane_for(1), plane_for(2)]


@case("layout-rgb-mitsuba", "Mitsuba 3 layout: R G B A plus S0.R .. S3.B, a different state per channel, "
      "mean reduction, Rec.709 grey", core=True)
def _():
    w, h = 32, 24
    r, g, b = rgb_states(w, h, 1001)
    part = Part(w, h, compression="piz")
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    part.add("R", "float", r[0]).add("G", "float", g[0]).add("B", "float", b[0]).add("A", "float", [1.0] * (w * h))
    return [part]


@case("layout-rgb-channel", "RGB channel reduction --channel G (grey still from all of S0)", reduction="channel:G",
      channel="G")
def _():
    w, h = 32, 24
    r, g, b = rgb_states(w, h, 1002)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    return [part]


@case("layout-xyz", "XYZ layout (S0.X S0.Y S0.Z ...): grey = S0.Y", core=False)
def _():
    w, h = 32, 24
    x, y, z = rgb_states(w, h, 1003)
    part = Part(w, h)
    add_suffixed(part, [("X", x), ("Y", y), ("Z", z)], "float")
    return [part]


@case("layout-generic", "generic colour suffixes (UV, IR, vis): plain-mean grey, strcmp channel order")
def _():
    w, h = 32, 24
    a, b, c = rgb_states(w, h, 1004)
    part = Part(w, h)
    add_suffixed(part, [("vis", a), ("IR", b), ("UV", c)], "float")
    return [part]


@case("rgb-chromaticities", "RGB with a chromaticities attribute (ACEScg primaries): grey weights = Y row of "
      "the RGB->XYZ matrix")
def _():
    w, h = 32, 24
    r, g, b = rgb_states(w, h, 1005)
    part = Part(w, h, chromaticities=(0.713, 0.293, 0.165, 0.830, 0.128, 0.044, 0.32168, 0.33767))
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    return [part]


@case("grammar-ignored", "RGB Stokes next to channels that are not Stokes and must be ignored: R G B A Z "
      "depth.Z T.550nm S0.R.extra S4.R s0.r S0.A (alpha suffix)")
def _():
    w, h = 16, 12
    r, g, b = rgb_states(w, h, 1006)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    junk = [float((i * 7) % 5) - 2.0 for i in range(w * h)]
    for n in ("R", "G", "B", "A", "Z", "depth.Z", "T.550nm", "S0.R.extra", "S4.R", "s0.r", "S0.A", "S1.A"):
        part.add(n, "half", junk)
    return [part]


def spectrum_states(nms, w, h, seed, dop_scale=1.0):
    rnd = random.Random(seed)
    per = []
    for li, nm in enumerate(nms):
        sts = [state(rnd.uniform(0.1, 1.0), dop_scale * rnd.uniform(0.0, 0.95), rnd.uniform(0, 180),
                     rnd.uniform(-40, 40)) for _ in range(8)]
        per.append(field(w, h, lambda x, y, sts=sts: sts[(y * 2 // h) * 4 + x * 4 // w]))
    return per


UNIFORM_NM = [400 + 20 * i for i in range(16)]            # 400..700 nm, 16 bands
NONUNIFORM_NM = [400, 405, 410, 415, 420, 425, 430, 435, 440, 445, 450, 550, 650]


@case("spectral-uniform", "spectral 400..700 nm every 20 nm (JCGT names S0.400,000000nm), half, "
      "polarisationHandedness right; cell-width mean and ybar grey", core=True)
def _():
    w, h = 32, 16
    per = spectrum_states(UNIFORM_NM, w, h, 2001)
    part = Part(w, h, handedness="right")
    add_suffixed(part, [(nm_suffix(nm), p) for nm, p in zip(UNIFORM_NM, per)], "half")
    return [part]


@case("spectral-nonuniform", "non-uniform grid 400..450 every 5 nm plus 550 and 650: cell widths (R6) "
      "weight the mean and the grey", core=True)
def _():
    w, h = 32, 16
    per = spectrum_states(NONUNIFORM_NM, w, h, 2002)
    part = Part(w, h)
    add_suffixed(part, [(nm_suffix(nm), p) for nm, p in zip(NONUNIFORM_NM, per)], "float")
    return [part]


@case("spectral-band", "band reduction 500-600 nm (inclusive; edges on the grid) on 400..700 every 20 nm",
      reduction="band:500-600nm", band=[500, 600])
def _():
    w, h = 32, 16
    per = spectrum_states(UNIFORM_NM, w, h, 2003)
    part = Part(w, h)
    add_suffixed(part, [(nm_suffix(nm), p) for nm, p in zip(UNIFORM_NM, per)], "float")
    return [part]


@case("spectral-channel", "channel reduction by wavelength in nm (--channel 550) on the non-uniform grid",
      reduction="channel:550,000000nm", channel="550")
def _():
    w, h = 32, 16
    per = spectrum_states(NONUNIFORM_NM, w, h, 2004)
    part = Part(w, h)
    add_suffixed(part, [(nm_suffix(nm), p) for nm, p in zip(NONUNIFORM_NM, per)], "half")
    return [part]


SPECTRAL_UNIT_SUFFIXES = [("0,4um", 400), ("450nm", 450), ("5e2nm", 500), ("0,00055mm", 550),
                          ("499,654096666667THz", 600), ("6,5e-7m", 650), ("700,5nm", 700.5)]


@case("spectral-units", "wavelength suffixes in several spellings: um, nm, exponent, mm, THz, m, decimal comma")
def _():
    w, h = 32, 16
    per = spectrum_states([nm for _, nm in SPECTRAL_UNIT_SUFFIXES], w, h, 2005)
    part = Part(w, h)
    add_suffixed(part, [(s, p) for (s, _), p in zip(SPECTRAL_UNIT_SUFFIXES, per)], "float")
    return [part]


@case("handedness-left", "polarisationHandedness = left: S3 negated on input (S2 != 0 and S3 != 0 "
      "everywhere, so a wrong S2 flip would show too)", core=True)
def _():
    st = [state(1.0, 0.9, psi, chi) for psi in (22.5, 67.5, 112.5, 157.5) for chi in (-30, -10, 15, 35)]
    w, h, pl = patches(st, 4, 6, 6)
    return [add_mono(Part(w, h, handedness="left"), pl, "float")]


@case("layer-prefix", "two Stokes layers (view.main RGB, aux mono) plus root R G B; --layer view.main",
      core=True, layer="view.main")
def _():
    w, h = 24, 16
    r, g, b = rgb_states(w, h, 3001)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half", prefix="view.main.")
    aux = field(w, h, lambda x, y: state(1.0, 1.0, 0, 0))
    add_mono(part, aux, "half", prefix="aux.")
    part.add("R", "half", r[0]).add("G", "half", g[0]).add("B", "half", b[0])
    return [part]


@case("s3-absent", "S0, S1, S2 only (S3 reads as 0): chirality is empty, TOP is cyan", core=True)
def _():
    st = [state(0.8, d, psi, 0) for d in (0.3, 0.7, 1.0) for psi in (10, 55, 100, 145)]
    w, h, pl = patches(st, 4, 6, 6)
    return [add_mono(Part(w, h), pl, "half", comps=(0, 1, 2))]


@case("s0-only", "S0 only (RGB): every pixel unpolarised, outputs are the grey or black (warning S0-only)")
def _():
    w, h = 16, 8
    r, g, b = rgb_states(w, h, 3002)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half", comps=(0,))
    return [part]


# -- storage

@case("storage-uint", "uint channels taken as-is (S0 up to 4e9, S1..S3 >= 0), exposure 0.25", exposure=0.25,
      exact=True)
def _():
    st = [(4, 2, 1, 3), (4, 0, 0, 4), (2, 1, 1, 1), (1, 0, 0, 0),
          (0, 0, 0, 0), (8, 1, 2, 3), (4000000000, 3000000000, 0, 0), (3, 3, 0, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "uint")]


@case("storage-mixed", "mixed storage types in one layer: S0 uint, S1 half, S2 float, S3 half")
def _():
    st = [(4, 2, -1, 3), (4, -3.5, 0.5, -1.5), (2, 0, -1.9, 0.5), (1, 0.25, 0.25, -0.25),
          (6, -2, 2, 0), (3, 1.5, -1.5, 1.5), (5, 0, 0, -4.5), (2, 1, 1, 1)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, ["uint", "half", "float", "half"])]


def smooth_rgb(w, h, seed):
    """A smooth RGB Stokes field without threshold crossings (for codec and geometry cases)."""
    rnd = random.Random(seed)
    ph = [rnd.uniform(0, 6.28) for _ in range(9)]

    def mk(c):
        def fn(x, y):
            u, v = (x + 0.5) / w, (y + 0.5) / h
            s0 = 0.3 + 0.6 * (0.5 + 0.5 * math.sin(3 * u + 2 * v + ph[3 * c]))
            d = 0.05 + 0.85 * (0.5 + 0.5 * math.cos(2 * u - 3 * v + ph[3 * c + 1]))
            psi = 180.0 * u + 40 * v + 30 * c
            chi = 40 * math.sin(4 * v + u + ph[3 * c + 2])
            return state(s0, d, psi, chi)
        return field(w, h, fn)
    return [mk(0), mk(1), mk(2)]


def codec_case(comp, typ, seed, core=False, h=23, spec="1.0", note="several chunks"):
    cid = "comp-" + comp

    @case(cid, "%s compression (%s RGB, 37x%d: odd size, %s)" % (comp.upper(), typ, h, note), core=core,
          spec=spec)
    def _():
        w = 37
        r, g, b = smooth_rgb(w, h, seed)
        part = Part(w, h, compression=comp)
        add_suffixed(part, [("R", r), ("G", g), ("B", b)], typ)
        return [part]


codec_case("none", "half", 4001)
codec_case("rle", "half", 4002)
codec_case("zips", "float", 4003)
codec_case("zip", "half", 4004, core=True)
codec_case("piz", "float", 4005)
codec_case("pxr24", "float", 4006)   # lossy for float: the file holds 24-bit floats
codec_case("b44", "half", 4007)      # lossy for half: 4x4 blocks
# Spec 1.1 cases (level full): DWAA (32 lines a chunk) and DWAB (256) are lossy for half channels named
# R, G, B (here S0.R .. S3.B, DCT at exrgen's dwaQuality 45); the expected PNGs are rendered from the
# decoded values (by polvis-c, cross-checked by independent.py, which decodes with the C++ library).
# Writing and reading them needs OpenEXRCore >= 3.3 (third_party/openexr.mk).
codec_case("dwaa", "half", 4008, h=70, spec="1.1", note="lossy DCT, three chunks")
codec_case("dwab", "half", 4009, h=70, spec="1.1", note="lossy DCT, one chunk")


@case("tiled", "tiled part, 16x16 tiles with partial tiles at the right and bottom (40x24), ZIP", core=True)
def _():
    w, h = 40, 24
    r, g, b = smooth_rgb(w, h, 5001)
    part = Part(w, h, tiles=(16, 16))
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    return [part]


@case("tiled-piz-float", "tiled part, 8x8 tiles, PIZ, float mono, odd size 29x19")
def _():
    w, h = 29, 19
    pl = smooth_rgb(w, h, 5002)[0]
    return [add_mono(Part(w, h, tiles=(8, 8), compression="piz"), pl, "float")]


@case("lineorder-decreasing", "scanline part written in decreasing y order (output row 0 is still minimum y)")
def _():
    w, h = 24, 40
    r, g, b = smooth_rgb(w, h, 5003)
    part = Part(w, h, lineorder="decreasing", compression="zip")
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    return [part]


@case("multipart", "two parts: 'preview' (R G B only, no Stokes) first, 'stokes' second: the default part is "
      "the first one with Stokes channels", core=True)
def _():
    w, h = 24, 16
    r, g, b = smooth_rgb(w, h, 5004)
    p0 = Part(w, h, name="preview")
    p0.add("R", "half", r[0]).add("G", "half", g[0]).add("B", "half", b[0])
    p1 = Part(w, h, name="stokes", compression="piz")
    add_suffixed(p1, [("R", r), ("G", g), ("B", b)], "float")
    return [p0, p1]


@case("multipart-select", "three parts with Stokes channels; --part 2 selects the third (different data, "
      "size and data window; the display window is shared, as EXR requires of multi-part files)", part="2")
def _():
    parts = []
    for i, (w, h) in enumerate(((16, 16), (20, 12), (28, 14))):
        pl = smooth_rgb(w, h, 5005 + i)[i]
        parts.append(add_mono(Part(w, h, name="view%d" % i, origin=(i * 3, -i), display=(0, 0, 31, 15),
                                   tiles=(8, 8) if i == 1 else None),
                              pl, "half"))
    return parts


@case("offset-window", "data window (10,10)-(21,17) inside a display window (0,0)-(31,31): output covers "
      "the data window only", core=True)
def _():
    w, h = 12, 8
    r, g, b = smooth_rgb(w, h, 5008)
    part = Part(w, h, origin=(10, 10), display=(0, 0, 31, 31))
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    return [part]


@case("negative-origin", "data window with a negative origin (-5,-3)-(14,6), display (0,0)-(15,15), tiled")
def _():
    w, h = 20, 10
    pl = smooth_rgb(w, h, 5009)[1]
    return [add_mono(Part(w, h, origin=(-5, -3), display=(0, 0, 15, 15), tiles=(8, 8)), pl, "float")]


@case("size-1x1", "a 1x1 image", exact=True)
def _():
    return [add_mono(Part(1, 1), [[0.5], [0.25], [-0.125], [0.25]], "half")]


@case("size-1xn", "a 1-pixel-wide column, 1x17")
def _():
    pl = field(1, 17, lambda x, y: state(0.9, (y + 0.5) / 17, 10 * y, 40 - 5 * y))
    return [add_mono(Part(1, 17), pl, "float")]


@case("size-nx1", "a 1-pixel-high row, 19x1")
def _():
    pl = field(19, 1, lambda x, y: state(0.9, 0.9, 9.5 * x + 1, -40 + 4.5 * x))
    return [add_mono(Part(19, 1, compression="rle"), pl, "half")]


# -- analytic scenes


def fresnel(n, cos_i):
    """Complex Fresnel amplitude coefficients (rs, rp) from air into index n (complex)."""
    sin_i2 = max(0.0, 1.0 - cos_i * cos_i)
    cos_t = cmath.sqrt(1 - sin_i2 / (n * n))
    rs = (cos_i - n * cos_t) / (cos_i + n * cos_t)
    rp = (n * cos_i - cos_t) / (n * cos_i + cos_t)
    return rs, rp


def sphere_field(w, h, n, incident, background):
    """Orthographic view of a sphere (radius 0.45 w) reflecting a uniform light of Stokes `incident`
    (image frame). Per pixel: the plane of incidence contains the view ray and the normal, s is the
    tangential direction; Mueller matrix of reflection in the s/p frame, rotated in and out."""
    cx, cy, rad = w / 2.0, h / 2.0, 0.45 * w

    def fn(x, y):
        nx = (x + 0.5 - cx) / rad
        ny = -(y + 0.5 - cy) / rad      # y up
        r2 = nx * nx + ny * ny
        if r2 >= 1.0:
            return background
        cos_i = math.sqrt(1.0 - r2)
        rs, rp = fresnel(n, cos_i)
        Rs, Rp = abs(rs) ** 2, abs(rp) ** 2
        c = rs * rp.conjugate()
        alpha = math.atan2(ny, nx) + math.pi / 2   # s direction (tangential), from image right, y up
        ca, sa = math.cos(2 * alpha), math.sin(2 * alpha)
        i0, q, u, v = incident
        ql, ul = q * ca + u * sa, -q * sa + u * ca                 # into the s/p frame
        o0 = 0.5 * (Rs + Rp) * i0 + 0.5 * (Rs - Rp) * ql
        o1 = 0.5 * (Rs - Rp) * i0 + 0.5 * (Rs + Rp) * ql
        o2 = c.real * ul + c.imag * v
        o3 = -c.imag * ul + c.real * v
        return (o0, o1 * ca - o2 * sa, o1 * sa + o2 * ca, o3)      # back to the image frame
    return field(w, h, fn)


@case("sphere-dielectric", "closed-form Fresnel reflection of unpolarised light on a glass sphere (n = 1.5), "
      "orthographic: tangential linear polarisation, DOP 1 at the Brewster ring; exposure 4", core=True,
      exposure=4.0)
def _():
    pl = sphere_field(64, 64, 1.5, (1.0, 0.0, 0.0, 0.0), (0.1, 0.0, 0.0, 0.0))
    return [add_mono(Part(64, 64, compression="zip"), pl, "float")]


GOLD = {"R": complex(0.166, 3.15), "G": complex(0.43, 2.455), "B": complex(1.38, 1.9)}  # ~650/550/450 nm


@case("sphere-gold", "closed-form Fresnel reflection of +45-degree linear light on a gold sphere (complex n "
      "per R G B): phase retardance gives S3 of both signs", core=True)
def _():
    per = [(c, sphere_field(64, 64, GOLD[c], (1.0, 0.0, 1.0, 0.0), (0.2, 0.0, 0.0, 0.0))) for c in "RGB"]
    part = Part(64, 64, compression="piz")
    add_suffixed(part, per, "float")
    return [part]


# -- exposure

@case("exposure-explicit", "explicit exposure k = 3.5 on a dim image (grey and overlays scale, modes do not)",
      exposure=3.5)
def _():
    w, h = 32, 16
    r, g, b = smooth_rgb(w, h, 6001)
    for p in (r, g, b):
        for k in range(4):
            p[k] = [v * 0.2 for v in p[k]]
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    return [part]


@case("exposure-auto", "automatic exposure (R8: 0.18 / geometric mean of finite Y > 0; the recorded k is "
      "passed explicitly), with zero, negative and NaN pixels excluded from the mean", core=True,
      exposure=None, exposure_rule="auto", exact=True)
def _():
    w, h = 32, 16

    def fn(x, y):
        if y == 0 and x < 4:
            return [(0, 0, 0, 0), (-1, 0, 0, 0), (NAN, 0, 0, 0), (INF, 0, 0, 0)][x]
        s0 = 0.02 * 100.0 ** ((x + 0.5) / w)
        return state(s0, (y + 0.5) / h, 12 * x, 0)
    return [add_mono(Part(w, h), field(w, h, fn), "float")]


# -- error cases (spec 13.1: a conforming tool refuses these inputs; no PNG may be written)

def simple_rgb(w=8, h=4, comps=(0, 1, 2, 3), suffixes=("R", "G", "B"), prefix="", part=None):
    planes = field(w, h, lambda x, y: state(0.5, 0.5, 30, 10))
    part = part or Part(w, h)
    add_suffixed(part, [(sfx, planes) for sfx in suffixes], "half", prefix=prefix, comps=comps)
    return part


@case("error-bad-handedness", "polarisationHandedness = 'Left' (case-sensitive): POLVIS_ERR_BAD_HANDEDNESS",
      core=True, error="POLVIS_ERR_BAD_HANDEDNESS")
def _():
    return [simple_rgb(part=Part(8, 4, handedness="Left"))]


@case("error-empty-handedness", "polarisationHandedness = '' (empty): POLVIS_ERR_BAD_HANDEDNESS",
      error="POLVIS_ERR_BAD_HANDEDNESS")
def _():
    return [simple_rgb(part=Part(8, 4, handedness=""))]


@case("error-ambiguous-layer", "two layers with Stokes channels (a., b.) and no --layer: "
      "POLVIS_ERR_AMBIGUOUS_LAYER", core=True, error="POLVIS_ERR_AMBIGUOUS_LAYER")
def _():
    part = simple_rgb(prefix="a.")
    return [simple_rgb(prefix="b.", part=part)]


@case("error-no-such-layer", "--layer c on a file whose Stokes layers are a and b: POLVIS_ERR_NO_SUCH_LAYER",
      layer="c", error="POLVIS_ERR_NO_SUCH_LAYER")
def _():
    part = simple_rgb(prefix="a.")
    return [simple_rgb(prefix="b.", part=part)]


@case("error-no-stokes", "only R G B A (no Stokes channel): POLVIS_ERR_NO_STOKES", error="POLVIS_ERR_NO_STOKES")
def _():
    part = Part(8, 4)
    for n in "RGBA":
        part.add(n, "half", [0.5] * 32)
    return [part]


@case("error-mixed-mono", "mono S0 S1 S2 next to S0.R .. S2.B in the root layer: POLVIS_ERR_MIXED_LAYOUT",
      error="POLVIS_ERR_MIXED_LAYOUT")
def _():
    part = simple_rgb(comps=(0, 1, 2))
    add_mono(part, field(8, 4, lambda x, y: state(0.5, 0.5, 0, 0)), "half", comps=(0, 1, 2))
    return [part]


@case("error-mixed-spectral", "wavelength suffixes (550nm, 600nm) mixed with R: POLVIS_ERR_MIXED_LAYOUT",
      error="POLVIS_ERR_MIXED_LAYOUT")
def _():
    return [simple_rgb(suffixes=("550nm", "600nm", "R"))]


@case("error-s1-without-s2", "S0 and S1 but no S2: POLVIS_ERR_MISSING_COMPONENT",
      error="POLVIS_ERR_MISSING_COMPONENT")
def _():
    return [simple_rgb(comps=(0, 1))]


@case("error-no-s0", "S1 S2 S3 without S0: POLVIS_ERR_MISSING_COMPONENT", error="POLVIS_ERR_MISSING_COMPONENT")
def _():
    return [simple_rgb(comps=(1, 2, 3))]


@case("error-missing-channel", "S1.B missing while S0 has R G B: POLVIS_ERR_MISSING_CHANNEL",
      core=True, error="POLVIS_ERR_MISSING_CHANNEL")
def _():
    part = simple_rgb(comps=(0, 2, 3))
    planes = field(8, 4, lambda x, y: state(0.5, 0.5, 30, 10))
    part.add("S1.R", "half", planes[1]).add("S1.G", "half", planes[1])
    return [part]


@case("error-bad-channel-name", "malformed wavelength suffix S0.550fm (fm is no SI prefix of the grammar): "
      "POLVIS_ERR_BAD_CHANNEL_NAME", error="POLVIS_ERR_BAD_CHANNEL_NAME")
def _():
    return [simple_rgb(suffixes=("500nm", "550fm"))]


@case("error-bad-wavelength", "wavelength 0 nm: POLVIS_ERR_BAD_WAVELENGTH", error="POLVIS_ERR_BAD_WAVELENGTH")
def _():
    return [simple_rgb(suffixes=("0nm", "550nm"))]


@case("error-duplicate-wavelength", "550nm and 0,55um name one wavelength: POLVIS_ERR_DUPLICATE_WAVELENGTH",
      error="POLVIS_ERR_DUPLICATE_WAVELENGTH")
def _():
    return [simple_rgb(suffixes=("550nm", "0,55um"))]


@case("error-no-such-channel", "--channel Q on an RGB layout: POLVIS_ERR_NO_SUCH_CHANNEL",
      reduction="channel:Q", channel="Q", error="POLVIS_ERR_NO_SUCH_CHANNEL")
def _():
    return [simple_rgb()]


@case("error-band-not-spectral", "--band 500-600 on an RGB layout: POLVIS_ERR_BAD_BAND",
      reduction="band:500-600nm", band=[500, 600], error="POLVIS_ERR_BAD_BAND")
def _():
    return [simple_rgb()]


@case("error-band-empty", "--band 560-590 between the channels 550 and 600 nm: POLVIS_ERR_BAD_BAND",
      reduction="band:560-590nm", band=[560, 590], error="POLVIS_ERR_BAD_BAND")
def _():
    return [simple_rgb(suffixes=("500nm", "550nm", "600nm"))]


# -- spec 1.1, level ext: the polariser simulation and intensity image (16), the component plots (17)

FILTER_OUTPUTS = [("intensity", "none"), ("polariser.linear.0", "none"), ("polariser.linear.90", "none"),
                  ("polariser.linear.45", "none"), ("polariser.linear.135", "none"),
                  ("polariser.linear.30", "none"), ("polariser.linear.112.5", "none"),
                  ("polariser.circular.right", "none"), ("polariser.circular.left", "none")]
COMPONENT_OUTPUTS = [(m, o) for m in ("s1", "s2", "s3", "s1.raw", "s2.raw", "s3.raw") for o in OVERLAYS]


def ext_case(cid, tests, outputs, **kw):
    return case(cid, tests, spec="1.1", level="ext", outputs=outputs, **kw)


@ext_case("ext-polariser-mono", "polariser (linear 0, 90, 45, 135, 30, 112.5; circular right, left) and "
          "intensity images of pure, elliptical and partial states, mono half; the H/V pair of [WW10] Fig. 8",
          FILTER_OUTPUTS + [("polariser.sweep.8", "none")], exact=True)
def _():
    st = [(1, 1, 0, 0), (1, -1, 0, 0), (1, 0, 1, 0), (1, 0, -1, 0), (1, 0, 0, 1), (1, 0, 0, -1),
          (1, 0, 0, 0), (0.5, 0.25, 0.125, 0.125), state(0.8, 0.9, 22.5, 10), state(0.6, 0.7, 150, -20),
          state(1.5, 0.5, 70, 30), (0, 0, 0, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "half")]


@ext_case("ext-polariser-rgb", "polariser and intensity images of an RGB Mitsuba-like layout, a different state "
          "per channel: per-channel transmission (16.4), k = 0.7", FILTER_OUTPUTS, exposure=0.7)
def _():
    w, h = 16, 12
    r, g, b = rgb_states(w, h, 3001)
    part = Part(w, h, compression="piz")
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    return [part]


@ext_case("ext-polariser-xyz", "polariser images of an XYZ layout: the IEC 61966-2-1 matrix (16.5)", FILTER_OUTPUTS[:4] + FILTER_OUTPUTS[7:])
def _():
    w, h = 16, 12
    x, y, z = rgb_states(w, h, 3002)
    part = Part(w, h)
    add_suffixed(part, [("X", x), ("Y", y), ("Z", z)], "float")
    return [part]


@ext_case("ext-polariser-generic", "polariser images of a generic layout (vis, IR, UV): grey with the plain mean "
          "(16.4)", FILTER_OUTPUTS[:4])
def _():
    w, h = 16, 12
    a, b, c = rgb_states(w, h, 3003)
    part = Part(w, h)
    add_suffixed(part, [("vis", a), ("IR", b), ("UV", c)], "float")
    return [part]


@ext_case("ext-polariser-spectral", "polariser and intensity images of a spectral layout (400..700 nm): colour "
          "through CIE 1931 xbar ybar zbar and the IEC matrix (16.6)", FILTER_OUTPUTS)
def _():
    w, h = 16, 8
    per = spectrum_states(UNIFORM_NM, w, h, 3004)
    part = Part(w, h)
    add_suffixed(part, [(nm_suffix(nm), p) for nm, p in zip(UNIFORM_NM, per)], "half")
    return [part]


@ext_case("ext-polariser-spectral-ir", "spectral layout outside 360..830 nm (900..1000 nm): Ysum = 0, the filter "
          "images are grey with the Delta weights (16.4)", FILTER_OUTPUTS[:2] + [("polariser.circular.right", "none")])
def _():
    w, h = 8, 8
    nms = [900, 950, 1000]
    per = spectrum_states(nms, w, h, 3005)
    part = Part(w, h)
    add_suffixed(part, [(nm_suffix(nm), p) for nm, p in zip(nms, per)], "float")
    return [part]


@ext_case("ext-polariser-left", "polarisationHandedness left: S3 is negated before the circular analysers (2.5)",
          [("polariser.circular.right", "none"), ("polariser.circular.left", "none"), ("s3", "none")], exact=True)
def _():
    st = [(1, 0, 0, 1), (1, 0, 0, -1), (1, 0.5, 0.25, 0.5), (1, 0, 0, 0.25)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h, handedness="left"), pl, "float")]


@ext_case("ext-polariser-invalid", "filter images of NaN, +-Inf, S0 < 0, S0 = 0 and DOP > 1 pixels: no validity "
          "test, clamp01 per channel (16.7)", FILTER_OUTPUTS[:3] + [("polariser.circular.right", "none"),
                                                                   ("s1", "none"), ("s1", "direct")], exact=True)
def _():
    st = [(NAN, 0, 0, 0), (1, NAN, 0, 0), (1, 0, 0, INF), (INF, 0, 0, 0), (-1, 0.5, 0, 0), (0, 0.5, 0, 0),
          (1, 1.5, 0, 0), (0.5, 0.25, 0, 0)]
    w, h, pl = patches(st, 4, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@ext_case("ext-components-mono", "Stokes component plots s1, s2, s3, normalised and raw (k = 0.6), in the three "
          "compositions: pure, elliptical and partial states, mono float", COMPONENT_OUTPUTS, exposure=0.6)
def _():
    rnd = random.Random(3006)
    st = [(1, 1, 0, 0), (1, -1, 0, 0), (1, 0, 1, 0), (1, 0, -1, 0), (1, 0, 0, 1), (1, 0, 0, -1), (1, 0, 0, 0)]
    st += [state(rnd.uniform(0.2, 1.6), rnd.uniform(0.05, 0.95), rnd.uniform(0, 180), rnd.uniform(-44, 44))
           for _ in range(17)]
    w, h, pl = patches(st, 6, 4, 4)
    return [add_mono(Part(w, h), pl, "float")]


@ext_case("ext-components-rgb", "component plots of an RGB layout (the reduced mean, Rec.709 grey), k = 1.3",
          [(m, o) for m in ("s1", "s2", "s3") for o in OVERLAYS], exposure=1.3)
def _():
    w, h = 16, 12
    r, g, b = rgb_states(w, h, 3007)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "half")
    return [part]


# -- spec 1.1, level ext: the wavelength spread (19) and glyphs (20)

SPREAD_NM = [400, 450, 500, 550, 600, 650, 700]
SPREAD_OUTPUTS = [(m, o) for m in ("dop-spread", "aolp-spread") for o in OVERLAYS]


def spread_field(nms, w, h, seed):
    """Per channel planes over w x h: a gold-like column block (one plane, DOP falling with the
    wavelength), H/V alternating channels, planes turning 30 degrees a channel, random states, a NaN
    channel and an S0 < 0 channel in single pixels; S0 varies so that the grey base shows."""
    rnd = random.Random(seed)
    per = [[[0.0] * (w * h) for _ in range(4)] for _ in nms]
    for y in range(h):
        for x in range(w):
            kind = (x // 4) % 4
            psi0 = rnd.uniform(0, 180)
            for li, nm in enumerate(nms):
                s0 = 0.3 + 0.6 * ((x + 2 * y + li) % 7) / 7.0
                if kind == 0:
                    s = state(s0, 0.9 * (1.0 - li / len(nms)) + 0.02, 20 + 5 * y, 0)
                elif kind == 1:
                    s = state(s0, 0.7, 0 if li % 2 == 0 else 90, 0)
                elif kind == 2:
                    s = state(s0, 0.6, psi0 + 30 * li, 10 * (li - 3))
                else:
                    s = state(s0, rnd.uniform(0.05, 0.95), rnd.uniform(0, 180), rnd.uniform(-40, 40))
                if (x, y) == (5, 1) and li == 2:
                    s = (NAN, 0.0, 0.0, 0.0)
                if (x, y) == (9, 2) and li == 4:
                    s = (-0.5, 0.1, 0.0, 0.0)
                for k in range(4):
                    per[li][k][y * w + x] = s[k]
    return per


@ext_case("ext-spread-spectral", "DOP and AoLP spread over wavelength (19.2-19.4), 7 channels 400..700 nm, "
          "Delta weights: a gold-like block, H/V alternating channels, turning planes, random states, a NaN "
          "and an S0 < 0 channel", SPREAD_OUTPUTS, exposure=0.9)
def _():
    w, h = 16, 8
    per = spread_field(SPREAD_NM, w, h, 4001)
    part = Part(w, h)
    add_suffixed(part, [("%dnm" % nm, p) for nm, p in zip(SPREAD_NM, per)], "float")
    return [part]


@ext_case("ext-spread-band", "the spread over a BAND selection (450-600 nm): channels of weight 0 are left out "
          "(19.2), the NaN channel among them", [("dop-spread", "none"), ("aolp-spread", "none"),
                                                  ("dop-spread", "luminance")],
          reduction="band:450-600nm", band=[450, 600])
def _():
    w, h = 16, 8
    per = spread_field(SPREAD_NM, w, h, 4002)
    part = Part(w, h)
    add_suffixed(part, [("%dnm" % nm, p) for nm, p in zip(SPREAD_NM, per)], "half")
    return [part]


@ext_case("ext-spread-rgb", "the spread of an RGB layout (plain weights); mono-like states give 0",
          [("dop-spread", "none"), ("aolp-spread", "direct")], exposure=1.2)
def _():
    w, h = 16, 12
    r, g, b = rgb_states(w, h, 4003)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    return [part]


# -- spec 1.1, level ext: the per-channel sheet (19.1); expected PNGs by independent.py, label strips not compared

SHEET_NM = [400, 475, 550, 625, 700]


@ext_case("ext-per-channel-spectral", "per-channel sheets (19.1) of 5 wavelengths 400..700 nm, 12x6: 3 columns, "
          "2 rows, one empty cell; modes 1-5, s2, s3 raw and glyphs, one k for every tile; a NaN and an S0 < 0 "
          "channel in single pixels", [("per-channel.dop", "direct"), ("per-channel.top", "none"),
                                       ("per-channel.plane", "luminance"), ("per-channel.chirality", "direct"),
                                       ("per-channel.sanity", "none"), ("per-channel.s2", "none"),
                                       ("per-channel.s3.raw", "luminance"), ("per-channel.glyphs.4.1.5", "none")],
          exposure=0.9, requires=["per-channel"], expected_by="independent")
def _():
    w, h = 12, 6
    per = spread_field(SHEET_NM, w, h, 4101)
    part = Part(w, h)
    add_suffixed(part, [("%dnm" % nm, p) for nm, p in zip(SHEET_NM, per)], "half")
    return [part]


@ext_case("ext-per-channel-rgb", "per-channel sheets (19.1) of an RGB layout, 10x8: 2 columns, 2 rows (the fourth "
          "cell black); the tiles are the CHANNEL reductions R, G, B with the Rec.709 grey of all three",
          [("per-channel.dop", "none"), ("per-channel.plane", "direct"), ("per-channel.sanity", "luminance"),
           ("per-channel.s1", "direct")], exposure=1.1, requires=["per-channel"], expected_by="independent")
def _():
    w, h = 10, 8
    r, g, b = rgb_states(w, h, 4102)
    part = Part(w, h)
    add_suffixed(part, [("R", r), ("G", g), ("B", b)], "float")
    return [part]


GLYPH_OUTPUTS = [("glyphs.8.1", "none"), ("glyphs.8.2.5", "none"), ("glyphs.16.3", "none"), ("glyphs.6.0.75", "none")]


@ext_case("ext-glyphs-mono", "glyph overlay (20): cells of pure, elliptical, partial and noisy states; a cell "
          "of H and V halves (no glyph), NaN and S0 <= 0 pixels left out of the cell mean, DOP > 1 clamped, "
          "weak DOP (no glyph); N 8, 16, 6 and widths 1, 2.5, 3, 0.75; mono float", GLYPH_OUTPUTS, exposure=0.8)
def _():
    rnd = random.Random(4004)
    w, h = 40, 24
    cells = [state(1, 1, 0, 0), state(1, 1, 90, 0), state(1, 1, 30, 0), state(1, 1, 135, 0), state(1, 1, 0, 45),
             state(1, 1, 0, -45), state(1, 0.9, 60, 20), state(1, 0.5, 22.5, -15), "HV", "NAN",
             state(1, 1.3, 110, 0), state(1, 0.03, 45, 0), "NOISE", state(1, 0.75, 160, 30), "NEG"]
    planes = [[0.0] * (w * h) for _ in range(4)]
    for y in range(h):
        for x in range(w):
            ci = (y // 8) * 5 + x // 8
            c = cells[ci]
            s0 = 0.4 + 0.5 * ((3 * x + 5 * y) % 11) / 11.0
            if c == "HV":
                s = state(s0, 0.8, 0 if (y % 8) < 4 else 90, 0)
            elif c == "NAN":
                s = (NAN, 0.0, 0.0, 0.0) if (x + y) % 3 == 0 else state(s0, 0.7, 75, 5)
            elif c == "NOISE":
                s = state(s0, rnd.uniform(0.3, 0.9), 50 + rnd.uniform(-25, 25), rnd.uniform(-10, 10))
            elif c == "NEG":
                s = (-s0, 0.1, 0.0, 0.0) if (x + y) % 2 == 0 else state(s0, 0.6, 10, -25)
            else:
                s = tuple(s0 * v for v in c)
            for k in range(4):
                planes[k][y * w + x] = s[k]
    return [add_mono(Part(w, h), planes, "float")]


# ---- threshold lint (R15) -----------------------------------------------------------------------


def lint(c, parts):
    """Checks every stored channel tuple against the sanity thresholds; returns a list of problems."""
    problems = []
    for pi, part in enumerate(parts):
        groups = {}
        for name, typ, vals in part.channels:
            m = re.match(r"^(?:(.*)\.)?S([0-3])(?:\.(.+))?$", name)
            if not m or (m.group(3) or "") in ("A",) or (m.group(3) and "." in m.group(3)):
                continue
            key = (m.group(1), m.group(3))
            groups.setdefault(key, [None] * 4)[int(m.group(2))] = [stored(v, typ) for v in vals]
        for key, comps in groups.items():
            if comps[0] is None:
                continue
            n = len(comps[0])
            for i in range(n):
                s = [comps[k][i] if comps[k] is not None else 0.0 for k in range(4)]
                if not all(math.isfinite(v) for v in s):
                    continue
                p = math.sqrt(s[1] * s[1] + s[2] * s[2] + s[3] * s[3])
                if s[0] == 0:
                    t = DELTA
                    if p != 0 and abs(p - t) < REL_GAP * t:
                        problems.append("%s part %d %s px %d: P %r near delta" % (c["id"], pi, key, i, p))
                elif s[0] > 0:
                    t = (1 + EPS) * s[0] + DELTA
                    if abs(p - t) < REL_GAP * t:
                        problems.append("%s part %d %s px %d: P %r near (1+eps)S0+delta %r"
                                        % (c["id"], pi, key, i, p, t))
    return problems


# ---- exposure (R8), for the auto case: mono layouts only (the auto case is mono) -----------------


def auto_exposure(parts):
    part = parts[0]
    s0 = [stored(v, t) for n, t, vals in part.channels if n == "S0" for v in vals]
    logs = 0.0
    count = 0
    for y in s0:
        if math.isfinite(y) and y > 0:
            logs += math.log(y)
            count += 1
    return 1.0 if count == 0 else 0.18 / math.exp(logs / count)


# ---- writing inputs -----------------------------------------------------------------------------


def write_manifest(parts, d):
    lines = ["# generated by conformance/gen/make_corpus.py - do not edit"]
    ri = 0
    for part in parts:
        lines.append("part" + (" " + part.name if part.name else ""))
        lines.append("size %d %d" % (part.w, part.h))
        if part.origin:
            lines.append("origin %d %d" % part.origin)
        if part.display:
            lines.append("display %d %d %d %d" % part.display)
        lines.append("compression %s" % part.compression)
        if part.tiles:
            lines.append("tiles %d %d" % part.tiles)
        if part.lineorder:
            lines.append("lineorder %s" % part.lineorder)
        if part.handedness is not None:
            lines.append("attr-string polarisationHandedness %s" % part.handedness)
        if part.chromaticities:
            lines.append("attr-chromaticities " + " ".join(repr(v) for v in part.chromaticities))
        for name, typ, vals in part.channels:
            fn = "c%03d.f64" % ri
            ri += 1
            with open(os.path.join(d, fn), "wb") as f:
                f.write(struct.pack("<%dd" % len(vals), *vals))
            lines.append("channel %s %s %s" % (name, typ, fn))
    path = os.path.join(d, "manifest.txt")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def make_input(c, exrgen, out_path):
    parts = c["build"]()
    probs = lint(c, parts)
    if probs:
        raise SystemExit("make_corpus: %s: values too close to a threshold (R15):\n  %s"
                         % (c["id"], "\n  ".join(probs[:10])))
    tmp = tempfile.mkdtemp(prefix="polvis-gen-")
    try:
        man = write_manifest(parts, tmp)
        p = subprocess.run([exrgen, man, "-o", out_path], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if p.returncode != 0:
            raise SystemExit("make_corpus: %s: exrgen failed (%d): %s" % (c["id"], p.returncode,
                                                                          p.stderr.decode().strip()))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return parts


def sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def corpus_digest(cases_dir, version):
    """sha256 over "<id>/<file> <sha256 of the file>" lines, every file (case.json included) of every case
    whose case.json has "spec": version, sorted: the fingerprint spec section 13.3 records for it."""
    lines = []
    for cid in sorted(os.listdir(cases_dir)):
        d = os.path.join(cases_dir, cid)
        cj = os.path.join(d, "case.json")
        if os.path.isdir(d) and os.path.isfile(cj) and json.load(open(cj)).get("spec") == version:
            for fn in sorted(os.listdir(d)):
                lines.append("%s/%s %s\n" % (cid, fn, sha256(os.path.join(d, fn))))
    return hashlib.sha256("".join(lines).encode()).hexdigest()


def same_content(exrdump, a, b):
    """Whether two EXR files have the same parts, attributes and samples as build/tests-cli/exrdump prints
    them (every sample as an exact hex float); None when exrdump is not built or cannot read them."""
    if not exrdump or not os.path.isfile(exrdump):
        return None
    out = []
    for path in (a, b):
        p = subprocess.run([exrdump, path], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        if p.returncode != 0:
            return None
        out.append(p.stdout)
    return out[0] == out[1]


def select(ids):
    if not ids:
        return CASES
    want = ids.split(",")
    known = {c["id"]: c for c in CASES}
    bad = [i for i in want if i not in known]
    if bad:
        raise SystemExit("make_corpus: unknown case(s): %s" % ", ".join(bad))
    return [known[i] for i in want]


def reduction_args(params):
    red = params["reduction"]
    args = []
    if red.startswith("channel:"):
        args += ["--channel", params["channel"]]
    elif red.startswith("band:"):
        args += ["--band", "%.17g-%.17g" % tuple(params["band"])]
    if params.get("layer") is not None:
        args += ["--layer", params["layer"]]
    if params.get("part") is not None:
        args += ["--part", params["part"]]
    return args


def png_text(path):
    """tEXt chunks of a PNG (to read the k an auto-exposure run recorded)."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    import pngread
    return pngread.read_png(path).text


def cmd_build(a):
    root = os.path.abspath(a.corpus)
    cases_dir = os.path.join(root, "cases")
    os.makedirs(cases_dir, exist_ok=True)
    for c in select(a.cases):
        d = os.path.join(cases_dir, c["id"])
        if os.path.isdir(d):
            shutil.rmtree(d)
        os.makedirs(d)
        inp = os.path.join(d, "input.exr")
        parts = make_input(c, a.exrgen, inp)
        params = dict(c["parameters"])
        extra = reduction_args(params)
        if params["exposure_rule"] == "auto":
            tmp = os.path.join(d, "auto.png")
            run_cli(a.cli, ["--mode", "dop", "--overlay", "direct", "--exposure", "auto"] + extra, inp, tmp)
            text = png_text(tmp)
            os.remove(tmp)
            k_cli = float(text.get("polvis:exposure", "nan"))
            k_own = auto_exposure(parts)
            if text.get("polvis:exposure-rule") != "auto" or abs(k_cli - k_own) > 1e-12 * k_own:
                raise SystemExit("make_corpus: %s: CLI auto exposure %r (rule %r) != own R8 value %r"
                                 % (c["id"], k_cli, text.get("polvis:exposure-rule"), k_own))
            params["exposure"] = k_cli
        outputs = []
        hashes = {"input.exr": sha256(inp)}
        if c["error"]:
            # an error case: the reference CLI must refuse the input with its input-error status 2
            out = os.path.join(d, "refused.png")
            argv = [a.cli, "-q", "--mode", "dop", "--overlay", "none", "--exposure", "%.17g" % params["exposure"]]
            p = subprocess.run(argv + extra + [inp, "-o", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            if p.returncode != CLI_INPUT_ERROR or os.path.exists(out) or not p.stderr.strip():
                raise SystemExit("make_corpus: %s: the reference CLI did not refuse the input (exit %d, "
                                 "stderr %r)" % (c["id"], p.returncode, p.stderr.decode().strip()))
            outputs.append({"mode": "dop", "overlay": "none", "expected": None})
        todo = c["outputs"] if c["outputs"] else [(m, o) for m in MODES for o in OVERLAYS]
        if c["expected_by"] == "independent" and not c["error"]:
            # spec 19.1: the expected sheets come from independent.py; polvis-c must agree outside the strips
            if not a.independent:
                raise SystemExit("make_corpus: %s: the expected PNGs come from independent.py: give --independent CMD"
                                 % c["id"])
            names = ["%s-%s" % mo for mo in todo]
            p = subprocess.run(shlex.split(a.independent) + ["--exposure", "%.17g" % params["exposure"]] + extra +
                               [inp, "--outdir", d, "--outputs", ",".join(names)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE)
            if p.returncode != 0:
                raise SystemExit("make_corpus: %s: independent.py failed (%d): %s" % (c["id"], p.returncode,
                                                                                     p.stderr.decode().strip()))
        for mode, ov in (todo if not c["error"] else ()):
            fn = "%s-%s.png" % (mode, ov)
            entry = {"mode": mode, "overlay": ov, "expected": fn}
            if c["expected_by"] == "independent":
                ignore = sheet_strips(parts, mode)
                entry["ignore"] = ignore
                cli_out = os.path.join(d, "polvis-c.png")
                run_cli(a.cli, token_args(mode) + ["--overlay", ov, "--exposure", "%.17g" % params["exposure"]]
                        + extra, inp, cli_out)
                diff = masked_peak(os.path.join(d, fn), cli_out, ignore)
                os.remove(cli_out)
                if diff > TOLERANCE["peak"]:
                    raise SystemExit("make_corpus: %s %s: polvis-c differs from independent.py by %s codes outside "
                                     "the label strips: do NOT commit" % (c["id"], fn, diff))
            else:
                run_cli(a.cli, token_args(mode) + ["--overlay", ov, "--exposure", "%.17g" % params["exposure"]]
                        + extra, inp, os.path.join(d, fn))
            outputs.append(entry)
            hashes[fn] = sha256(os.path.join(d, fn))
        meta = {"id": c["id"], "spec": c["spec"], "tests": c["tests"],
                "level": c["level"], **({"requires": c["requires"]} if c["requires"] else {}), "input": "input.exr",
                "parameters": {k: v for k, v in params.items() if v is not None},
                "tolerance": TOLERANCE, "outputs": outputs, "sha256": hashes,
                **({"expect_error": {"code": c["error"], "polvis_c_exit": CLI_INPUT_ERROR,
                                     "message": p.stderr.decode().strip().replace(inp, "input.exr")}} if c["error"] else {}),
                "generator": "conformance/gen/make_corpus.py; expected PNGs by polvis-c (reference CLI)"
                if c["expected_by"] != "independent" else
                "conformance/gen/make_corpus.py; expected PNGs by independent.py (from the spec text), polvis-c "
                "agreeing within 1 code outside the label strips"}
        with open(os.path.join(d, "case.json"), "w") as f:
            json.dump(meta, f, indent=1)
            f.write("\n")
        print("make_corpus: %s" % c["id"])
    write_levels(root)  # also with --cases: levels and the table follow from the generator and case.json
    write_readme_table(root)
    for v in sorted({c["spec"] for c in CASES}):
        print("make_corpus: spec %s corpus digest: `%s` (spec section 13.3 must record this value)"
              % (v, corpus_digest(cases_dir, v)))


SHEET_GUTTER, SHEET_LABEL = 4, 14  # spec 19.1


def sheet_strips(parts, mode):
    """The label strips [x, y, w, h] of a per-channel sheet (spec 19.1) of the case's one part: not compared."""
    if not mode.startswith("per-channel."):
        return []
    part = parts[0]
    n = len({ch[0].split(".", 1)[1] for ch in part.channels if ch[0].startswith("S0.")}) or 1
    cols = 1
    while cols * cols < n:
        cols += 1
    return [[(i % cols) * (part.w + SHEET_GUTTER), (i // cols) * (part.h + SHEET_LABEL + SHEET_GUTTER), part.w,
             SHEET_LABEL] for i in range(n)]


def masked_peak(a, b, rects):
    """The peak difference of two PNGs outside the rectangles (999 for another size)."""
    sys.path.insert(0, os.path.join(REPO, "conformance"))
    import pngread
    x, y = pngread.read_png(a), pngread.read_png(b)
    if (x.width, x.height) != (y.width, y.height):
        return 999
    peak = 0
    for yy in range(x.height):
        for xx in range(x.width):
            if any(r[0] <= xx < r[0] + r[2] and r[1] <= yy < r[1] + r[3] for r in rects):
                continue
            i = 3 * (yy * x.width + xx)
            peak = max(peak, max(abs(x.rgb[i + k] - y.rgb[i + k]) for k in range(3)))
    return peak


def token_args(tok):
    """polvis-c options of a mode token (a 1.0 mode, or a spec 13.4 token of the ext level)."""
    if tok.startswith("per-channel."):  # spec 19.1
        return ["--per-channel"] + token_args(tok[len("per-channel."):])
    if tok == "intensity":
        return ["--mode", "intensity"]
    if tok.startswith("polariser.linear."):
        return ["--mode", "polariser", "--polariser", "linear:" + tok[len("polariser.linear."):]]
    if tok.startswith("polariser.circular."):
        return ["--mode", "polariser", "--polariser", "circular:" + tok[len("polariser.circular."):]]
    if tok.startswith("polariser.sweep."):
        return ["--mode", "polariser", "--polariser-sweep", tok[len("polariser.sweep."):]]
    if tok.endswith(".raw"):
        return ["--mode", tok[:-4], "--raw"]
    if tok.startswith("glyphs."):  # spec 20.7: glyphs.<N>.<W> (overlay none)
        _, n, w = tok.split(".", 2)
        return ["--mode", "glyphs", "--cell", n, "--line-width", w]
    return ["--mode", tok]


def run_cli(cli, args, inp, out):
    argv = [cli] + args + [inp, "-o", out]
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0 or not os.path.isfile(out):
        raise SystemExit("make_corpus: reference CLI failed (%d): %s\n  %s"
                         % (p.returncode, " ".join(argv), p.stderr.decode().strip()))


def write_levels(root):
    ld = os.path.join(root, "levels")
    os.makedirs(ld, exist_ok=True)
    with open(os.path.join(ld, "core.txt"), "w") as f:
        f.write("# polvis conformance level core: the essential subset (generated by make_corpus.py)\n")
        for c in CASES:
            if c["core"]:
                f.write(c["id"] + "\n")
    with open(os.path.join(ld, "full.txt"), "w") as f:
        f.write("# polvis conformance level full: every case of the modes 1-5 (generated by make_corpus.py)\n")
        for c in CASES:
            if c["level"] != "ext":
                f.write(c["id"] + "\n")
    with open(os.path.join(ld, "ext.txt"), "w") as f:
        f.write("# polvis conformance level ext: the spec 1.1 plots (filter images, component plots, "
                "wavelength spread, glyphs, camera input; generated by make_corpus.py)\n")
        for cid in ext_ids():
            f.write(cid + "\n")


def ext_ids():
    """The cases of level ext: the generator's ext cases, then the camera cases (spec E.11)."""
    return [c["id"] for c in CASES if c["level"] == "ext"] + camera_ids()


BEGIN = "<!-- BEGIN CASE TABLE (generated by conformance/gen/make_corpus.py) -->"
END = "<!-- END CASE TABLE -->"


def case_table(root):
    rows = ["| case | level | parameters | tests |", "|---|---|---|---|"]
    for c in CASES:
        cj = os.path.join(root, "cases", c["id"], "case.json")
        params = json.load(open(cj))["parameters"] if os.path.isfile(cj) else c["parameters"]
        ps = ["k=%s%s" % ("%.6g" % params["exposure"] if params.get("exposure") else "?",
                          " (auto)" if params.get("exposure_rule") == "auto" else "")]
        if params.get("reduction", "mean") != "mean":
            ps.append(params["reduction"])
        for k in ("layer", "part"):
            if params.get(k) is not None:
                ps.append("%s=%s" % (k, params[k]))
        if c["error"]:
            ps.append("**refuse: %s**" % c["error"])
        rows.append("| `%s` | %s | %s | %s |" % (c["id"], c["level"], ", ".join(ps),
                                                 c["tests"].replace("|", "\\|")))
    for cid, tests, args, ins, outs in camera_cases():
        rows.append("| `%s` | ext | k=1, camera: `%s`, requires camera | %s |" % (cid, " ".join(args),
                                                                               tests.replace("|", "\\|")))
    return "\n".join(rows)


def write_readme_table(root):
    path = os.path.join(root, "README.md")
    text = open(path).read() if os.path.isfile(path) else BEGIN + "\n" + END + "\n"
    if BEGIN not in text or END not in text:
        text += "\n" + BEGIN + "\n" + END + "\n"
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(path, "w") as f:
        f.write(head + BEGIN + "\n" + case_table(root) + "\n" + END + tail)


def cmd_inputs(a):
    os.makedirs(a.out, exist_ok=True)
    for c in select(a.cases):
        d = os.path.join(a.out, c["id"])
        os.makedirs(d, exist_ok=True)
        make_input(c, a.exrgen, os.path.join(d, "input.exr"))


def cmd_check(a):
    root = os.path.abspath(a.corpus)
    cases_dir = os.path.join(root, "cases")
    bad = []
    passed = 0
    known = [c["id"] for c in CASES] + camera_ids()
    present = sorted(os.listdir(cases_dir)) if os.path.isdir(cases_dir) else []
    for extra in sorted(set(present) - set(known)):
        bad.append("%s: directory in cases/ that make_corpus.py does not define" % extra)
    lv_full = os.path.join(root, "levels", "full.txt")
    lv_core = os.path.join(root, "levels", "core.txt")

    def ids(p):
        return [l.split("#")[0].strip() for l in open(p) if l.split("#")[0].strip()] if os.path.isfile(p) else None
    if ids(lv_full) != [c["id"] for c in CASES if c["level"] != "ext"]:
        bad.append("levels/full.txt does not list exactly the generator's cases of levels core and full")
    if ids(os.path.join(root, "levels", "ext.txt")) != ext_ids():
        bad.append("levels/ext.txt does not list exactly the generator's ext cases (camera cases included)")
    if ids(lv_core) != [c["id"] for c in CASES if c["core"]]:
        bad.append("levels/core.txt does not list exactly the generator's core cases")
    notes, recoded = [], []
    tmp = tempfile.mkdtemp(prefix="polvis-corpus-check-")
    try:
        for c in CASES:
            d = os.path.join(cases_dir, c["id"])
            cj = os.path.join(d, "case.json")
            problems = []
            if not os.path.isfile(cj):
                bad.append("%s: no case.json" % c["id"])
                continue
            meta = json.load(open(cj))
            hashes = meta.get("sha256", {})
            listed = set(hashes)
            files = set(os.listdir(d)) - {"case.json"}
            if files != listed:
                problems.append("files %s differ from the sha256 list %s" % (sorted(files), sorted(listed)))
            for fn, h in sorted(hashes.items()):
                p = os.path.join(d, fn)
                if not os.path.isfile(p) or sha256(p) != h:
                    problems.append("%s: sha256 differs from case.json" % fn)
            if meta.get("spec") != c["spec"]:
                problems.append("spec version %r != %s" % (meta.get("spec"), c["spec"]))
            if meta.get("requires", []) != c["requires"]:
                problems.append("requires %r != generator's %r" % (meta.get("requires"), c["requires"]))
            if meta.get("tolerance") != TOLERANCE:
                problems.append("tolerance %r != %r" % (meta.get("tolerance"), TOLERANCE))
            want = {k: v for k, v in c["parameters"].items() if v is not None}
            got = dict(meta.get("parameters", {}))
            if c["parameters"]["exposure_rule"] == "auto":
                got.pop("exposure", None)
            if got != want:
                problems.append("parameters %r != generator's %r" % (got, want))
            regen = os.path.join(tmp, c["id"] + ".exr")
            try:
                make_input(c, a.exrgen, regen)
            except SystemExit as e:
                if not any(pt.compression in ("dwaa", "dwab") for pt in c["build"]()) or "exrgen failed (4)" not in str(e):
                    raise
                # OpenEXRCore 3.1 cannot write DWAA/DWAB (exrgen exit 4): only the sha256 checks apply
                notes.append("%s: not regenerated: this exrgen's OpenEXRCore cannot write DWAA/DWAB (>= 3.3 can)"
                             % c["id"])
                regen = None
            if regen and sha256(regen) != hashes.get("input.exr"):
                # The compressed bytes depend on the deflate library (OpenEXRCore 3.1 uses zlib, 3.3
                # libdeflate): then the header and every sample, as exrdump reads them, must be identical.
                same = same_content(a.exrdump, regen, os.path.join(d, "input.exr"))
                if same is None:
                    problems.append("regenerated input.exr is not bit-identical to the committed one (and "
                                    "%s, which compares the decoded contents, is not built)" % a.exrdump)
                elif not same:
                    problems.append("regenerated input.exr differs from the committed one (header or samples)")
                else:
                    recoded.append(c["id"])
            if problems:
                bad.extend("%s: %s" % (c["id"], p) for p in problems)
            else:
                passed += 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    # the camera cases (spec E.11): regenerated input PNGs bit-identical, case.json as generated, every sha256
    cam_passed, cam_bad = camera_check(cases_dir, camera_cases())
    passed += cam_passed
    bad.extend(cam_bad)
    # The corpus is normative (spec section 13.3): it may only change together with the spec, which names
    # its version in its title, in include/polvis.h, and records the digest of the whole corpus.
    extra = 0
    m = re.search(r'#define POLVIS_SPEC_VERSION_STRING "([^"]*)"', open(HEADER_FILE).read())
    if not m or m.group(1) != SPEC_VERSION:
        bad.append("include/polvis.h implements spec %r, spec/polvis-spec.md is version %s"
                   % (m.group(1) if m else None, SPEC_VERSION))
        extra += 1
    recorded = DIGEST_RE.findall(open(SPEC_FILE, encoding="utf-8").read())
    versions = sorted({c["spec"] for c in CASES})
    digest_bad = False
    if sorted(v for v, _ in recorded) != versions:
        bad.append("spec/polvis-spec.md section 13.3 records digests for %s, the corpus has cases of %s"
                   % ([v for v, _ in recorded], versions))
        digest_bad = True
    for v, want in recorded:
        digest = corpus_digest(cases_dir, v)
        if digest != want:
            bad.append("the spec %s corpus digest is %s, spec/polvis-spec.md section 13.3 records %s: the corpus "
                       "changed without a spec change (a new expected output needs a spec version bump, the new "
                       "digest in 13.3 and a CHANGELOG entry in the same commit)" % (v, digest, want))
            digest_bad = True
    if digest_bad:
        extra += 1
    else:
        passed += 1
    if recoded:
        print("corpus-check: note: %d regenerated inputs have other compressed bytes than the committed ones (another "
              "deflate library) but the same header and samples (e.g. %s)" % (len(recoded), ", ".join(recoded[:3])))
    for n in notes:
        print("corpus-check: note: %s" % n)
    for b in bad:
        print("corpus-check: FAIL %s" % b)
    failed = len(CASES) + len(camera_ids()) + 1 - passed
    print("corpus-check: %d passed, %d failed%s" % (passed, failed, "" if not bad else " (%d problems)" % len(bad)))
    return 1 if bad else 0


def main(argv):
    ap = argparse.ArgumentParser(prog="make_corpus.py", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("inputs")
    p.add_argument("--exrgen", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--cases")
    p = sub.add_parser("build")
    p.add_argument("--exrgen", required=True)
    p.add_argument("--cli", required=True)
    p.add_argument("--independent", help="command of independent.py (the expected PNGs of the cases it renders)")
    p.add_argument("--corpus", required=True)
    p.add_argument("--cases")
    p = sub.add_parser("check")
    p.add_argument("--exrgen", required=True)
    p.add_argument("--corpus", required=True)
    p.add_argument("--exrdump", help="build/tests-cli/exrdump (default: beside EXRGEN), to compare decoded "
                   "contents when the compressed bytes differ")
    sub.add_parser("list")
    a = ap.parse_args(argv)
    if a.cmd == "inputs":
        cmd_inputs(a)
    elif a.cmd == "build":
        cmd_build(a)
    elif a.cmd == "check":
        if not a.exrdump:
            a.exrdump = os.path.join(os.path.dirname(os.path.abspath(a.exrgen)), "tests-cli", "exrdump")
        return cmd_check(a)
    elif a.cmd == "list":
        for c in CASES:
            print("%s%s" % (c["id"], "  (core)" if c["core"] else ""))
    return 0


# ---- Camera input (spec Appendix E): level ext, "spec": "1.1" --------------------------------------------
#
#     make_corpus.py camera build --cli POLVIS_C --corpus CONFDIR [--check-tool CMD]
#         write CONFDIR/cases/<id>/: the input PNG(s), the expected PNGs (rendered by the reference
#         CLI) and case.json; with --check-tool, refuse to write unless that tool (independent.py) agrees
#     make_corpus.py camera check --corpus CONFDIR [--tool CMD] [--cases ID,...]
#         regenerate every input PNG and compare it (and every sha256) with the committed case; with --tool,
#         run CMD on every output and compare its pixels with the expected PNG (1 code, spec 13.1)
#
# CMD is a command line with the placeholders {args} (the case's camera options, e.g. --camera sony-mono),
# {inputs} (the input PNG paths), {mode}, {overlay}, {exposure} and {output}. The cases live in cases/
# with "spec": "1.1" (they enter the 1.1 digest of spec 13.3, never the 1.0 one), "requires": ["camera"]
# (spec 13.5), "inputs" and "camera" (the runner's {input} and {camera}, spec E.11); `make_corpus.py check`
# (corpus-check) checks them with the other cases: regenerated inputs bit-identical, every sha256.

CAMERA_DIR = "cases"
CAMERA_GENERATOR = ("conformance/gen/make_corpus.py camera; expected PNGs by polvis-c (reference CLI), "
                    "cross-checked with independent.py (within 1 code)")


def camera_meta(cid, tests, args, inputs, outs, hashes):
    """case.json of a camera case (spec E.11, 13.5): the runner's format, with inputs and camera options."""
    return {"id": cid, "spec": "1.1", "tests": tests, "level": "ext", "requires": ["camera"],
            "inputs": list(inputs), "camera": list(args),
            "parameters": {"exposure": 1.0, "exposure_rule": "explicit", "reduction": "mean"}, "tolerance": TOLERANCE,
            "outputs": [{"mode": m, "overlay": o, "expected": "%s-%s.png" % (m, o)} for m, o in outs],
            "sha256": dict(sorted(hashes.items())), "generator": CAMERA_GENERATOR}


def camera_ids():
    return [c[0] for c in camera_cases()]
CAMERA_SENSOR = ((90, 45), (135, 0))  # spec (E-1)


def camera_png(w, h, depth, codes):
    """A greyscale PNG, filter 0, stored (level 0) deflate: byte-identical wherever zlib runs."""
    import zlib
    raw = bytearray()
    for y in range(h):
        raw.append(0)
        for x in range(w):
            raw += struct.pack(">H", codes[y][x]) if depth == 16 else bytes([codes[y][x]])

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(bytes(raw), 0)) + chunk(b"IEND", b""))


def camera_intensity(s, t):
    """Spec (E-6), with the exact cos/sin of the sensor angles."""
    c, sn = {0: (1.0, 0.0), 45: (0.0, 1.0), 90: (-1.0, 0.0), 135: (0.0, -1.0)}.get(t, (None, None))
    if c is None:
        c, sn = math.cos(math.radians(2 * t)), math.sin(math.radians(2 * t))
    return 0.5 * (s[0] + s[1] * c + s[2] * sn)


def camera_cases():
    """The camera cases: id, tests, camera options, inputs {name: (w, h, depth, codes)}, outputs."""
    all15 = [(m, o) for m in MODES for o in OVERLAYS]
    some = [("dop", "none"), ("top", "direct"), ("plane", "luminance"), ("sanity", "none"), ("sanity", "direct")]

    def q(v, full, black=0):
        return max(0, min(full, int(math.floor(v * (full - black) + black + 0.5))))

    def smooth(x, y, c=0):
        base = ((0.7, 0.35, -0.25), (0.55, -0.2, 0.3), (0.4, 0.1, 0.2))[c]
        return (base[0] + 0.1 * math.sin(x / 5.0), base[1] * math.cos(x / 6.0 + y / 9.0), base[2] * math.sin(y / 4.0 - x / 11.0))
    out = []
    w, h = 24, 16
    codes = [[q(camera_intensity(smooth(x, y), CAMERA_SENSOR[y % 2][x % 2]), 65535) for x in range(w)] for y in range(h)]
    out.append(("camera-mono-smooth", "sony-mono mosaic, 16-bit, of a smooth linear field: E.1-E.4, E.6",
                ["--camera", "sony-mono"], {"raw.png": (w, h, 16, codes)}, all15))
    codes = [[q(camera_intensity(smooth(x, y), CAMERA_SENSOR[y % 2][x % 2]), 4095, 64) for x in range(w)] for y in range(h)]
    codes[5][7] = 4095
    codes[12][20] = 4095
    out.append(("camera-mono-12bit-black-saturated", "sony-mono, 12 bits in 16, black 64, two saturated codes (E.3, E.5)",
                ["--camera", "sony-mono", "--bits", "12", "--black", "64"], {"raw.png": (w, h, 16, codes)}, some))
    col = lambda x, y: ((0, 1), (1, 2))[(y // 2) % 2][(x // 2) % 2]
    codes = [[q(camera_intensity(smooth(x, y, col(x, y)), CAMERA_SENSOR[y % 2][x % 2]), 65535) for x in range(w)]
             for y in range(h)]
    out.append(("camera-rgb-smooth", "sony-rgb mosaic (IMX250MYR), 16-bit: E.2, the two-stage E.4",
                ["--camera", "sony-rgb"], {"raw.png": (w, h, 16, codes)}, all15))
    ins = {}
    for t in (0, 45, 90, 135):
        ins["a%03d.png" % t] = (w, h, 8, [[q(camera_intensity(smooth(x, y), t), 255) for x in range(w)] for y in range(h)])
    out.append(("camera-angles-4", "four 8-bit exposures at 0, 45, 90, 135 degrees: E.6 closed form (E-8)",
                ["--angles", "0,45,90,135"], ins, all15))
    ins = {}
    for t in (0, 60, 120):
        ins["a%03d.png" % t] = (w, h, 16, [[q(camera_intensity(smooth(x, y), t), 65535) for x in range(w)] for y in range(h)])
    out.append(("camera-angles-3", "three 16-bit exposures at 0, 60, 120 degrees: E.6 least squares (libm)",
                ["--angles", "0,60,120"], ins, some))

    def full_state(x, y):
        s0, s1, s2 = smooth(x, y)
        return s0, s1 * 0.8, s2 * 0.8, 0.45 * math.sin(x / 5.0 - y / 3.0)
    ins = {}
    for t in (0, 45, 90, 135):
        ins["a%03d.png" % t] = (w, h, 16, [[q(camera_intensity(full_state(x, y)[:3], t), 65535) for x in range(w)]
                                          for y in range(h)])
    for t in (45, 135):  # behind the quarter-wave retarder: S3 takes the place of S2 (E-9)
        ins["q%03d.png" % t] = (w, h, 16, [[q(camera_intensity(tuple(full_state(x, y)[i] for i in (0, 1, 3)), t), 65535)
                                           for x in range(w)] for y in range(h)])
    out.append(("camera-angles-qwp", "four linear and two quarter-wave 16-bit exposures, elliptical states of "
                "both handednesses: E.6a", ["--angles", "0,45,90,135", "--qwp", "45,135"], ins,
                all15))
    return out


def camera_run(tool, args, inputs, mode, overlay, output):
    import shlex
    argv = []
    for tok in shlex.split(tool):
        if tok == "{args}":
            argv += args
        elif tok == "{inputs}":
            argv += inputs
        else:
            argv.append(tok.replace("{mode}", mode).replace("{overlay}", overlay).replace("{exposure}", "1")
                        .replace("{output}", output))
    p = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return p.returncode, p.stderr.decode("utf-8", "replace")


def camera_compare(a, b):
    sys.path.insert(0, os.path.join(REPO, "conformance"))
    import pngread
    x = pngread.decode_png(open(a, "rb").read())
    y = pngread.decode_png(open(b, "rb").read())
    if (x.width, x.height) != (y.width, y.height):
        return 999
    return max(abs(p - q) for p, q in zip(x.rgb, y.rgb))


def camera_main(argv):
    ap = argparse.ArgumentParser(prog="make_corpus.py camera")
    ap.add_argument("cmd", choices=("build", "check"))
    ap.add_argument("--cli")
    ap.add_argument("--corpus", required=True)
    ap.add_argument("--tool")
    ap.add_argument("--check-tool")
    ap.add_argument("--cases", help="ID,...: only these cases")
    a = ap.parse_args(argv)
    root = os.path.join(os.path.abspath(a.corpus), CAMERA_DIR)
    chosen = [c for c in camera_cases() if not a.cases or c[0] in a.cases.split(",")]
    for cid, tests, args, ins, outs in chosen:
        d = os.path.join(root, cid)
        blobs = {n: camera_png(*v) for n, v in ins.items()}
        if a.cmd == "build":
            if not a.cli:
                sys.exit("make_corpus.py camera build needs --cli")
            tmp = tempfile.mkdtemp(prefix="polvis-camera-")
            try:
                for n, b in blobs.items():
                    open(os.path.join(tmp, n), "wb").write(b)
                paths = [os.path.join(tmp, n) for n in sorted(blobs)]
                for m, o in outs:
                    rc, err = camera_run(a.cli + " -q {args} --mode {mode} --overlay {overlay} --exposure {exposure} "
                                         "{inputs} -o {output}", args, paths, m, o, os.path.join(tmp, "%s-%s.png" % (m, o)))
                    if rc:
                        sys.exit("make_corpus.py camera: %s %s-%s: the CLI failed: %s" % (cid, m, o, err.strip()))
                    if a.check_tool:
                        alt = os.path.join(tmp, "alt.png")
                        rc, err = camera_run(a.check_tool, args, paths, m, o, alt)
                        diff = camera_compare(alt, os.path.join(tmp, "%s-%s.png" % (m, o))) if rc == 0 else None
                        if rc or diff > TOLERANCE["peak"]:
                            sys.exit("make_corpus.py camera: %s %s-%s: the check tool disagrees (exit %d, %s): "
                                     "do NOT commit" % (cid, m, o, rc, err.strip() or "%s codes" % diff))
                        os.unlink(alt)
                os.makedirs(d, exist_ok=True)
                for fn in os.listdir(d):
                    os.unlink(os.path.join(d, fn))
                for fn in os.listdir(tmp):
                    shutil.copy(os.path.join(tmp, fn), os.path.join(d, fn))
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
            meta = camera_meta(cid, tests, args, sorted(blobs), outs,
                               {fn: sha256(os.path.join(d, fn)) for fn in sorted(os.listdir(d))})
            with open(os.path.join(d, "case.json"), "w") as f:
                json.dump(meta, f, indent=1)
                f.write("\n")
            print("camera: wrote %s" % cid)
    if a.cmd == "check":
        passed, bad = camera_check(root, chosen, a.tool)
        for b in bad:
            print("camera-corpus: FAIL %s" % b)
        print("camera-corpus: %d passed, %d failed" % (passed, len(chosen) - passed))
        return 1 if bad else 0
    return 0


def camera_check(root, chosen, tool=None):
    """(passed, problems) of the camera cases `chosen` (camera_cases() entries) under root (= cases/)."""
    bad, passed = [], 0
    for cid, tests, args, ins, outs in chosen:
        d = os.path.join(root, cid)
        blobs = {n: camera_png(*v) for n, v in ins.items()}
        problems = []
        cj = os.path.join(d, "case.json")
        if not os.path.isfile(cj):
            bad.append("%s: no case.json" % cid)
            continue
        meta = json.load(open(cj))
        want = camera_meta(cid, tests, args, sorted(blobs), outs, meta.get("sha256", {}))
        if meta != want:
            problems.append("case.json is not what the generator writes (spec 1.1, level ext, requires camera, "
                            "inputs, camera options, outputs)")
        files = set(os.listdir(d)) - {"case.json"}
        if files != set(meta.get("sha256", {})):
            problems.append("files %s differ from the sha256 list" % sorted(files))
        for fn, hh in sorted(meta.get("sha256", {}).items()):
            if not os.path.isfile(os.path.join(d, fn)) or sha256(os.path.join(d, fn)) != hh:
                problems.append("%s: sha256 differs from case.json" % fn)
        for n, b in blobs.items():
            if hashlib.sha256(b).hexdigest() != meta.get("sha256", {}).get(n):
                problems.append("regenerated %s is not bit-identical to the committed one" % n)
        if tool and not problems:
            tmp = tempfile.mkdtemp(prefix="polvis-camera-run-")
            try:
                paths = [os.path.join(d, n) for n in meta["inputs"]]
                for mo in ("%s-%s" % (x["mode"], x["overlay"]) for x in meta["outputs"]):
                    m, o = mo.split("-")
                    out = os.path.join(tmp, mo + ".png")
                    rc, err = camera_run(tool, args, paths, m, o, out)
                    if rc:
                        problems.append("%s: the tool failed (exit %d): %s" % (mo, rc, err.strip()[:200]))
                        continue
                    diff = camera_compare(out, os.path.join(d, mo + ".png"))
                    if diff > TOLERANCE["peak"]:
                        problems.append("%s: %d codes off the expected PNG" % (mo, diff))
            finally:
                shutil.rmtree(tmp, ignore_errors=True)
        if problems:
            bad.extend("%s: %s" % (cid, p) for p in problems)
        else:
            passed += 1
    return passed, bad


if __name__ == "__main__":
    if sys.argv[1:2] == ["camera"]:
        sys.exit(camera_main(sys.argv[2:]))
    sys.exit(main(sys.argv[1:]))
