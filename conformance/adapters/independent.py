#!/usr/bin/env python3
"""independent.py - a second, independent implementation of the polvis visualisation (spec 1.1).

Written from spec/polvis-spec.md (rules R1-R15) alone, in Python with numpy
(vectorised over pixels). It reads OpenEXR with the `openexr` PyPI package and writes the PNG itself
with zlib. It does NOT use libpolvis or polvis-c in any way. Its command line mirrors polvis-c's:

    independent.py --mode M [--overlay O] [--exposure K|auto] [--channel NAME | --band A-B]
                   [--layer L] [--part N|NAME] [--handedness left|right] [--break KIND]
                   INPUT.exr -o OUT.png
    independent.py --outdir DIR --outputs MODE-OVERLAY[,MODE-OVERLAY...] [the options above] INPUT.exr

The second form is the conformance runner's one-run-per-case protocol (conformance/README.md): one run
renders every listed output (e.g. dop-none,top-direct) and writes DIR/<mode>-<overlay>.png for each; on
any error it writes none of them.

--cache DIR is a speed-up for the runner's one-output-per-run protocol (not with --outdir): the first
call for an input renders all 15 mode x composition outputs with the same options and stores them under
DIR (keyed by the sha256 of the input, of this script and the options); later calls copy the stored PNG
without starting numpy. The outputs are byte-identical to uncached ones.

--break KIND deliberately violates the rules (for the conformance suite's negative test):
    alpha-once      overlays composite F*C + (1-F)*g (premultiplied; the rules apply F twice)
    swap-chirality  S3 > 0 shown yellow and S3 < 0 blue (the rules: S3 > 0 is blue)

Spec 1.1 (sections 16-17, corpus level ext): --mode also takes the output tokens of spec 13.4: intensity,
polariser.linear.<DEG>, polariser.circular.right|left, polariser.sweep.<N>, s1, s2, s3 and s1.raw, s2.raw,
s3.raw (filter images only with --overlay none). They are written from the text of sections 16-17 alone.
Sections 19-20: dop-spread, aolp-spread (any overlay) and glyphs.<N>.<W> (overlay none), from the text of
19.2-19.4 and 20.1-20.6 alone.

Exit status: 0 written; 1 usage error; 2 input error (unreadable file, bad layout, ...); 4 output error.
"""

import argparse
import math
import os
import re
import struct
import sys
import zlib

np = None  # numpy, imported in main() (after a --cache hit there is no need for it)

VERSION = "1.1"
HERE = os.path.dirname(os.path.abspath(__file__))
# The repository's one atomic-output writer for Python scripts (standard library only; it computes
# nothing and never imports polvis, so this implementation stays independent).
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "common"))
import tool_output  # noqa: E402
YBAR_CSV = os.path.join(HERE, "..", "..", "spec", "cie1931-ybar-1nm.csv")
XZBAR_CSV = os.path.join(HERE, "..", "..", "spec", "cie1931-xbar-zbar-1nm.csv")
# spec 13.4: the output tokens of 1.1 cases
EXT_TOKEN_RE = re.compile(r"^(intensity|s[123](\.raw)?|polariser\.(linear\.[0-9]+(\.[0-9]+)?|circular\.(right|left)"
                          r"|sweep\.[1-9][0-9]*)|dop-spread|aolp-spread|glyphs\.[1-9][0-9]*\.[0-9]+(\.[0-9]+)?)$")
# spec 19.1: the per-channel sheet of a mode (1-5, s1..s3 normalised or raw, glyphs)
SHEET_RE = re.compile(r"^per-channel\.(dop|top|plane|chirality|sanity|s[123](\.raw)?|glyphs\.[1-9][0-9]*\.[0-9]+(\.[0-9]+)?)$")
SHEET_GUTTER = 4   # (19.1) black pixels between tiles
SHEET_LABEL = 14   # (19.1) the label strip above each tile

EPS = 1e-3
DELTA = 2.0 ** -23
WAVE_RE = re.compile(r"^([0-9]+(,[0-9]*)?|,[0-9]+)([eE][+-]?[0-9]+)?(Y|Z|E|P|T|G|M|k|h|da|d|c|m|u|n|p)?(m|Hz)$")
PREFIX = {"Y": 24, "Z": 21, "E": 18, "P": 15, "T": 12, "G": 9, "M": 6, "k": 3, "h": 2, "da": 1, "d": -1,
          "c": -2, "m": -3, "u": -6, "n": -9, "p": -12, None: 0}
STOKES_TOKENS = ("S0", "S1", "S2", "S3")


class InputError(Exception):
    """Bad input: the message is printed as 'independent.py: FILE: message', exit 2."""


# ---- R1 / R2: channel names and wavelengths ----------------------------------------------------

def round_half_away(x):
    f = math.floor(x)
    return int(f + 1) if x - f >= 0.5 else int(f)


def classify(name):
    """R1. Returns None (not Stokes), or (layer, component, suffix) with suffix None for mono."""
    head, dot, base = name.rpartition(".")
    if base in STOKES_TOKENS:
        return head, int(base[1]), None
    if not dot or head == "":
        return None
    lay, _, tok = head.rpartition(".")
    if tok not in STOKES_TOKENS:
        return None
    if base == "A":
        return None
    return lay, int(tok[1]), base


def wavelength_fm(suffix):
    """R1/R2: femtometres of a wavelength suffix, None for a colour suffix; InputError if malformed."""
    m = WAVE_RE.match(suffix)
    if not m:
        if suffix[:1] in "0123456789," and suffix[:1] != "" and (suffix.endswith("m") or suffix.endswith("Hz")):
            raise InputError("bad channel name: malformed wavelength suffix %r" % suffix)
        return None
    mant = m.group(1).replace(",", ".")
    e = int(m.group(3)[1:]) if m.group(3) else 0
    p = PREFIX[m.group(4)]
    if m.group(5) == "m":
        v = round_half_away_checked(float("%se%d" % (mant, e + p + 15)))
    else:
        f = float("%se%d" % (mant, e + p))
        lam = 299792458.0 / f if f != 0 else math.inf
        v = round_half_away_checked(lam * 1e15)
    if v is None or not (1 <= v <= 2 ** 53):
        raise InputError("bad wavelength %r" % suffix)
    return v


def round_half_away_checked(x):
    if not math.isfinite(x):
        return None
    return round_half_away(x)


# ---- R3: layout ---------------------------------------------------------------------------------

class Layout:
    pass


def build_layout(names, layer=None):
    """names: channel names of the part. Returns a Layout (kind, channels in order, component map)."""
    layers = {}
    for n in names:
        c = classify(n)
        if c is None:
            continue
        lay, comp, suf = c
        layers.setdefault(lay, []).append((comp, suf, n))
    if layer is not None:
        if layer not in layers:
            raise InputError("no such layer %r" % layer)
        chosen = layer
    else:
        if not layers:
            raise InputError("no Stokes channels")
        if len(layers) > 1:
            raise InputError("several layers hold Stokes channels: %s" % ", ".join(sorted(layers)))
        chosen = next(iter(layers))
    entries = layers[chosen]
    mono = [e for e in entries if e[1] is None]
    suff = [e for e in entries if e[1] is not None]
    L = Layout()
    L.layer = chosen
    if mono and suff:
        raise InputError("mixed layout: mono and suffixed Stokes channels in layer %r" % chosen)
    comps = {}  # comp -> {key: channel name}
    if mono:
        L.kind = "mono"
        for comp, _, n in mono:
            comps.setdefault(comp, {})["S0"] = n
        keys = ["S0"]
        L.suffix = {"S0": "S0"}
        L.nm = {}
    else:
        waves = {}
        for comp, suf, n in suff:
            waves[n] = wavelength_fm(suf)
        isw = [waves[n] is not None for _, _, n in suff]
        if any(isw) and not all(isw):
            raise InputError("mixed layout: wavelength and other suffixes in layer %r" % chosen)
        L.suffix = {}
        if all(isw):
            L.kind = "spectral"
            for comp, suf, n in suff:
                key = waves[n]
                if key in comps.get(comp, {}):
                    raise InputError("duplicate wavelength %s" % n)
                comps.setdefault(comp, {})[key] = n
                if comp == 0:
                    L.suffix[key] = suf
        else:
            for comp, suf, n in suff:
                comps.setdefault(comp, {})[suf] = n
                if comp == 0:
                    L.suffix[suf] = suf
        if 0 not in comps:
            raise InputError("missing component S0")
        s0keys = set(comps[0])
        if not all(isw):
            if s0keys == {"R", "G", "B"}:
                L.kind = "rgb"
            elif s0keys == {"X", "Y", "Z"}:
                L.kind = "xyz"
            else:
                L.kind = "generic"
        if L.kind == "spectral":
            keys = sorted(s0keys)
        else:
            first = [k for k in ("R", "G", "B") if k in s0keys]
            keys = first + sorted((k for k in s0keys if k not in ("R", "G", "B")),
                                  key=lambda s: s.encode("utf-8"))
    if 0 not in comps:
        raise InputError("missing component S0")
    if (1 in comps) != (2 in comps):
        raise InputError("missing component: S1 and S2 must come together")
    for comp in (1, 2, 3):
        if comp in comps and set(comps[comp]) != set(comps[0]):
            raise InputError("missing channel in S%d" % comp)
    L.keys = keys
    L.comps = comps
    L.nm = {k: k / 1e6 for k in keys} if L.kind == "spectral" else {}
    return L


def cell_widths(nms):
    n = len(nms)
    if n == 1:
        return [1.0]
    d = [0.0] * n
    d[0] = nms[1] - nms[0]
    d[-1] = nms[-1] - nms[-2]
    for i in range(1, n - 1):
        d[i] = (nms[i + 1] - nms[i - 1]) / 2
    return d


def load_ybar():
    t = {}
    with open(YBAR_CSV) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            a, b = line.split(",")
            t[int(a)] = float(b)
    return t


def ybar(l, table):
    if not (360 <= l <= 830):
        return 0.0
    j = math.floor(l)
    if j == 830:
        return table[830]
    t = l - j
    return table[j] + t * (table[j + 1] - table[j])


def det3(a, b, c, d, e, f, g, h, i):
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def chroma_weights(ch):
    """Spec 9.2: the Y row of the RGB->XYZ matrix by Cramer's rule; InputError if unusable."""
    rx, ry, gx, gy, bx, by, wx, wy = [float(v) for v in ch]
    if not all(math.isfinite(v) for v in (rx, ry, gx, gy, bx, by, wx, wy)) or 0.0 in (ry, gy, by, wy):
        raise InputError("bad chromaticities %r" % (tuple(ch),))
    cols = [(x / y, 1.0, ((1 - x) - y) / y) for x, y in ((rx, ry), (gx, gy), (bx, by))]
    w = (wx / wy, 1.0, ((1 - wx) - wy) / wy)

    def det(c0, c1, c2):
        return det3(c0[0], c1[0], c2[0], c0[1], c1[1], c2[1], c0[2], c1[2], c2[2])
    dm = det(*cols)
    if dm == 0 or not math.isfinite(dm):
        raise InputError("bad chromaticities: singular primaries")
    out = []
    for j in range(3):
        cc = list(cols)
        cc[j] = w
        out.append(det(*cc) / dm)
    if not all(math.isfinite(v) for v in out) or sum_lr(out) == 0:
        raise InputError("bad chromaticities: unusable grey weights")
    return out


def weights(L, reduction, channel, band, chroma):
    """R5/R6/R7: reduction weights w, grey weights c, reduction text."""
    n = len(L.keys)
    if L.kind == "spectral":
        delta = cell_widths([L.nm[k] for k in L.keys])
    else:
        delta = [1.0] * n
    if reduction == "mean":
        w = list(delta) if L.kind == "spectral" else [1.0] * n
        text = "mean"
    elif reduction == "channel":
        idx = None
        if channel in L.suffix.values() or (L.kind == "mono" and channel == "S0"):
            for i, k in enumerate(L.keys):
                if L.suffix[k] == channel:
                    idx = i
        elif L.kind == "spectral" and re.match(r"^([0-9]+(\.[0-9]*)?|\.[0-9]+)$", channel):
            fm = round_half_away(float(channel + "e6"))
            if fm in L.keys:
                idx = L.keys.index(fm)
        if idx is None:
            raise InputError("no such channel %r" % channel)
        w = [0.0] * n
        w[idx] = 1.0
        text = "channel:" + L.suffix[L.keys[idx]]
    else:
        if L.kind != "spectral":
            raise InputError("bad band: not a spectral layout")
        a, b = band
        if not (math.isfinite(a) and math.isfinite(b) and a <= b):
            raise InputError("bad band")
        afm, bfm = round_half_away(a * 1e6), round_half_away(b * 1e6)
        w = [delta[i] if afm <= k <= bfm else 0.0 for i, k in enumerate(L.keys)]
        if not any(afm <= k <= bfm for k in L.keys):
            raise InputError("bad band: no channel inside")
        text = "band:%.17g-%.17gnm" % (a, b)
    if L.kind == "mono" or L.kind == "generic":
        c = [1.0] * n
    elif L.kind == "rgb":
        c = chroma_weights(chroma) if chroma is not None else [0.2126, 0.7152, 0.0722]
    elif L.kind == "xyz":
        c = [0.0, 1.0, 0.0]
    else:
        table = load_ybar()
        c = [ybar(L.nm[k], table) * delta[i] for i, k in enumerate(L.keys)]
        if sum_lr(c) == 0:
            c = list(delta)
    return w, c, text


def sum_lr(xs):
    s = 0.0
    for x in xs:
        s += x
    return s


# ---- EXR input ----------------------------------------------------------------------------------

def read_exr(path, part_sel):
    import OpenEXR
    try:
        f = OpenEXR.File(path, separate_channels=True)
    except Exception as e:  # the binding raises RuntimeError
        raise InputError("cannot read OpenEXR file (%s)" % e)
    parts = f.parts
    if part_sel is not None:
        if re.match(r"^[0-9]+$", part_sel):
            i = int(part_sel)
            if i >= len(parts):
                raise InputError("no part %s" % part_sel)
        else:
            names = [p.name() for p in parts]
            if part_sel not in names:
                raise InputError("no part named %r" % part_sel)
            i = names.index(part_sel)
    else:
        i = 0
        for j, p in enumerate(parts):
            if any(classify(n) is not None for n in p.channels):
                i = j
                break
    p = parts[i]
    h = p.header
    (x0, y0), (x1, y1) = [tuple(int(v) for v in a) for a in h["dataWindow"]]
    w, ht = x1 - x0 + 1, y1 - y0 + 1
    chans = {}
    for n, c in p.channels.items():
        if c.xSampling != 1 or c.ySampling != 1:
            raise InputError("subsampled channel %s" % n)
        a = np.asarray(c.pixels)
        if a.shape != (ht, w):
            raise InputError("channel %s has shape %s, data window %dx%d" % (n, a.shape, w, ht))
        chans[n] = a
    hand = h.get("polarisationHandedness")
    chroma = h.get("chromaticities")
    return chans, w, ht, hand, chroma


# ---- rendering ------------------------------------------------------------------------------------

def clamp01(x):
    x = np.where(np.isnan(x), 0.0, x)
    return np.minimum(np.maximum(x, 0.0), 1.0)


def render(chans, L, w, c, hsign, mode, overlay, k, brk, grey=None):
    """R4, R5, R7, R9-R12 over whole planes; returns ([R, G, B] linear planes, sanity causes).
    `grey` (tests only) replaces the grey luminance Y."""
    shape = next(iter(chans.values())).shape
    zeros = np.zeros(shape, dtype=np.float64)
    W = sum_lr(w)
    C = sum_lr(c)
    acc = [np.zeros(shape) for _ in range(4)]
    yacc = np.zeros(shape)
    cause = np.zeros(shape, dtype=np.int8)
    with np.errstate(all="ignore"):
        for i, key in enumerate(L.keys):
            s = []
            for comp in range(4):
                name = L.comps.get(comp, {}).get(key)
                s.append(chans[name].astype(np.float64) if name is not None else zeros)
            if 3 in L.comps:
                s[3] = s[3] * hsign
            # R12 per channel cause
            p = np.sqrt((s[1] * s[1] + s[2] * s[2]) + s[3] * s[3])
            finite = np.isfinite(s[0]) & np.isfinite(s[1]) & np.isfinite(s[2]) & np.isfinite(s[3])
            ch = np.zeros(shape, dtype=np.int8)
            ch = np.where(finite & (s[0] == 0) & (p > DELTA), 2, ch)
            ch = np.where(finite & (s[0] > 0) & (p > (1 + EPS) * s[0] + DELTA), 1, ch)
            ch = np.where(finite & (s[0] < 0), 3, ch)
            ch = np.where(~finite, 4, ch)
            cause = np.maximum(cause, ch)
            # spec 4.5 / 9.1: terms of weight exactly 0 are omitted (0 * NaN would be NaN)
            if w[i] != 0:
                for comp in range(4):
                    if comp in L.comps:
                        acc[comp] = acc[comp] + w[i] * s[comp]
            if c[i] != 0:
                yacc = yacc + c[i] * s[0]
        S0, S1, S2, S3 = [a / W for a in acc]
        Y = yacc / C if grey is None else grey
        g = clamp01(k * Y)
        P = np.sqrt((S1 * S1 + S2 * S2) + S3 * S3)
        # R9; spec 5.1 adds "P finite" (only binary64 callers can overflow the squares)
        valid = (np.isfinite(S0) & np.isfinite(S1) & np.isfinite(S2) & np.isfinite(S3) & np.isfinite(P)
                 & (S0 > 0))
        Ll = np.sqrt(S1 * S1 + S2 * S2)
        dop = np.where(valid, P / S0, 0.0)
        dolp = np.where(valid, Ll / S0, 0.0)
        docp = np.where(valid, np.abs(S3) / S0, 0.0)
        vp = valid & (P > 0)
        rL = np.where(vp, Ll / P, 0.0)
        rC = np.where(vp, np.abs(S3) / P, 0.0)
        if mode == "sanity":
            flag = {1: (1, 0, 1), 2: (0, 1, 1), 3: (1, 1, 0), 4: (1, 0, 0)}
            out = []
            for ci in range(3):
                base = zeros if overlay == "none" else g
                v = base
                for cz, col in flag.items():
                    v = np.where(cause == cz, float(col[ci]), v)
                out.append(v)
            return out, cause
        if mode == "dop":
            F = np.minimum(dop, 1.0)
            col = [np.where(valid, 1.0, 0.0), zeros, zeros]
        elif mode == "top":
            F = np.minimum(dop, 1.0)
            col = [rC, np.minimum(1.0, rL + rC), rL]
        elif mode == "plane":
            F = np.minimum(dolp, 1.0)
            vl = valid & (Ll > 0)
            u = np.where(vl, np.abs(S1) / Ll, 0.0)
            v = np.where(vl, np.abs(S2) / Ll, 0.0)
            R = np.where(S1 < 0, u, 0.0) + np.where(S2 > 0, v, 0.0)
            G = np.where(S1 > 0, u, 0.0) + np.where(S2 > 0, v, 0.0)
            B = np.where(S2 < 0, v, 0.0)
            col = [np.where(vl, R, 0.0), np.where(vl, G, 0.0), np.where(vl, B, 0.0)]
        elif mode in ("s1", "s2", "s3", "s1.raw", "s2.raw", "s3.raw"):
            # spec 17.1-17.2: v = Sj/S0 (or k*Sj raw) on valid pixels; C by the sign; F = min(|v|, 1)
            j = int(mode[1])
            Sj = (S1, S2, S3)[j - 1]
            v = np.where(valid, (k * Sj) if mode.endswith(".raw") else Sj / S0, 0.0)
            F = np.minimum(np.abs(v), 1.0)
            one = np.ones(shape)
            plus = {1: (zeros, one, zeros), 2: (one, one, zeros), 3: (zeros, zeros, one)}[j]
            minus = {1: (one, zeros, zeros), 2: (zeros, zeros, one), 3: (one, one, zeros)}[j]
            col = [np.where(v > 0, plus[q], np.where(v < 0, minus[q], 0.0)) for q in range(3)]
        elif mode == "chirality":
            F = np.minimum(docp, 1.0)
            pos = valid & (S3 > 0)
            neg = valid & (S3 < 0)
            if brk == "swap-chirality":
                pos, neg = neg, pos
            one = np.ones(shape)
            blue = (zeros, zeros, one)
            yellow = (one, one, zeros)
            col = [np.where(pos, blue[j], np.where(neg, yellow[j], 0.0)) for j in range(3)]
        else:
            raise ValueError(mode)
        col = [np.minimum(np.maximum(x, 0.0), 1.0) for x in col]
        out = []
        for cc in col:
            fc = F * cc
            if overlay == "none":
                o = fc
            elif brk == "alpha-once":
                o = fc + (1 - F) * g
            elif overlay == "direct":
                o = F * fc + (1 - F) * g
            else:
                o = F * (g * fc) + (1 - F) * g
            out.append(o)
        return out, cause


def load_xzbar():
    tx, tz = {}, {}
    with open(XZBAR_CSV) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            a, b, c = line.split(",")
            tx[int(a)], tz[int(a)] = float(b), float(c)
    return tx, tz


M_XYZ = ((3.2406, -1.5372, -0.4986), (-0.9689, 1.8758, 0.0415), (0.0557, -0.2040, 1.0570))  # (16.5)


def filter_cs(theta):
    """(16.1a): theta' in [0, 180); exact values at the multiples of 45 degrees."""
    t = math.fmod(theta, 180.0)
    if t < 0:
        t += 180.0
    if t == 180.0:
        t = 0.0
    exact = {0.0: (1.0, 0.0), 45.0: (0.0, 1.0), 90.0: (-1.0, 0.0), 135.0: (0.0, -1.0)}
    if t in exact:
        return exact[t]
    r = t * (3.141592653589793 / 90.0)
    return math.cos(r), math.sin(r)


def render_filter(chans, L, c, hsign, filt, theta, k):
    """Spec 16.1-16.7: [R, G, B] display values times k (before clamp01) of one filter image."""
    shape = next(iter(chans.values())).shape
    zeros = np.zeros(shape, dtype=np.float64)
    cc, ss = filter_cs(theta) if filt == "linear" else (0.0, 0.0)
    with np.errstate(all="ignore"):
        I = []
        for key in L.keys:
            s = []
            for comp in range(4):
                name = L.comps.get(comp, {}).get(key)
                s.append(chans[name].astype(np.float64) if name is not None else zeros)
            if 3 in L.comps:
                s[3] = s[3] * hsign
            if filt == "none":
                I.append(s[0])
            elif filt == "linear":
                I.append(((s[0] + s[1] * cc) + s[2] * ss) * 0.5)
            elif filt == "right":
                I.append((s[0] + s[3]) * 0.5)
            else:
                I.append((s[0] - s[3]) * 0.5)

        def mat(x, y, z):
            return [(m[0] * x + m[1] * y) + m[2] * z for m in M_XYZ]

        def wsum(ws):
            acc = None
            for wi, ii in zip(ws, I):
                if wi == 0:
                    continue
                acc = wi * ii if acc is None else acc + wi * ii
            return acc if acc is not None else zeros
        if L.kind == "rgb":
            v = list(I)
        elif L.kind == "xyz":
            v = mat(I[0], I[1], I[2])
        else:
            v = None
            if L.kind == "spectral":
                nms = [L.nm[key] for key in L.keys]
                d = cell_widths(nms)
                ty = load_ybar()
                tx, tz = load_xzbar()
                a = [ybar(l, tx) * di for l, di in zip(nms, d)]
                b = [ybar(l, ty) * di for l, di in zip(nms, d)]
                e = [ybar(l, tz) * di for l, di in zip(nms, d)]
                ysum = sum_lr(b)
                if ysum != 0:
                    v = mat(wsum(a) / ysum, wsum(b) / ysum, wsum(e) / ysum)
            if v is None:  # mono, generic, spectral outside 360-830 nm: the grey weights of 9.1
                g = wsum(c) / sum_lr(c)
                v = [g, g, g]
        return [k * x for x in v]


# ---- spec 1.1 sections 19-20: wavelength spread and glyphs (written from the text of 19.2-19.4, 20.1-20.6)


def channel_vectors(chans, L, hsign):
    """Per channel i (3.6 order) the four planes S0..S3 in binary64, handedness applied (2.5)."""
    shape = next(iter(chans.values())).shape
    out = []
    for key in L.keys:
        s = []
        for comp in range(4):
            name = L.comps.get(comp, {}).get(key)
            s.append(chans[name].astype(np.float64) if name is not None else np.zeros(shape))
        if 3 in L.comps:
            s[3] = s[3] * hsign
        out.append(s)
    return out


def reduced_planes(vecs, w, c):
    """(4.5) and (9.1): the reduced S0..S3 and Y, zero weights omitted, sums left to right."""
    shape = vecs[0][0].shape
    acc, yacc, first, yfirst = [np.zeros(shape) for _ in range(4)], np.zeros(shape), True, True
    with np.errstate(all="ignore"):
        for i, s in enumerate(vecs):
            if w[i] != 0:
                acc = [w[i] * s[k] if first else acc[k] + w[i] * s[k] for k in range(4)]
                first = False
            if c[i] != 0:
                yacc = c[i] * s[0] if yfirst else yacc + c[i] * s[0]
                yfirst = False
        W, C = sum_lr(w), sum_lr(c)
        return [a / W for a in acc], yacc / C


def valid_of(s0, s1, s2, s3):
    with np.errstate(all="ignore"):
        p = np.sqrt((s1 * s1 + s2 * s2) + s3 * s3)
        return (np.isfinite(s0) & np.isfinite(s1) & np.isfinite(s2) & np.isfinite(s3) & np.isfinite(p)
                & (s0 > 0)), p


def spread_planes(vecs, w):
    """(19.2), (19.3)."""
    shape = vecs[0][0].shape
    dmax, dmin = np.full(shape, -np.inf), np.full(shape, np.inf)
    num1, num2, den = np.zeros(shape), np.zeros(shape), np.zeros(shape)
    with np.errstate(all="ignore"):
        for i, s in enumerate(vecs):
            if w[i] == 0:
                continue
            ok, p = valid_of(*s)
            l = np.sqrt(s[1] * s[1] + s[2] * s[2])
            d = np.minimum(p / s[0], 1.0)
            dmax = np.where(ok, np.maximum(dmax, d), dmax)
            dmin = np.where(ok, np.minimum(dmin, d), dmin)
            num1 = np.where(ok, num1 + w[i] * (s[1] / s[0]), num1)
            num2 = np.where(ok, num2 + w[i] * (s[2] / s[0]), num2)
            den = np.where(ok, den + w[i] * (l / s[0]), den)
        any_ = np.isfinite(dmax)
        ds = np.where(any_, dmax - dmin, 0.0)
        good = any_ & (den > 0) & np.isfinite(den)
        av = np.where(good, clamp01(1.0 - np.sqrt(num1 * num1 + num2 * num2) / den), 0.0)
    return ds, av


def compose(col, F, g, overlay):
    """(8.1)-(8.3) for a colour col (3 planes or constants) and factor F."""
    if overlay == "none":
        return [F * cc for cc in col]
    if overlay == "direct":
        return [F * (F * cc) + (1.0 - F) * g for cc in col]
    return [F * (g * (F * cc)) + (1.0 - F) * g for cc in col]


def render_spread(vecs, w, c, which, overlay, k):
    """(19.4): mode 1 of (1, DOPspread, 0, 0) (red, F = DOPspread) or s2 of (1, 0, -AoLPspread, 0)
    (blue, F = AoLPspread), with the pixel's grey."""
    _, Y = reduced_planes(vecs, w, c)
    with np.errstate(all="ignore"):
        g = clamp01(k * Y)
    ds, av = spread_planes(vecs, w)
    F = np.minimum(ds if which == "dop-spread" else av, 1.0)
    on = F > 0
    if which == "dop-spread":
        col = [np.ones_like(F), np.zeros_like(F), np.zeros_like(F)]
    else:
        col = [np.zeros_like(F), np.zeros_like(F), np.where(on, 1.0, 0.0)]
    return compose(col, F, g, overlay)


def render_glyphs(vecs, w, c, n, lw, k):
    """Section 20 on the whole image: the grey base, then one glyph per whole cell."""
    S, Y = reduced_planes(vecs, w, c)
    h, wd = Y.shape
    with np.errstate(all="ignore"):
        g = clamp01(k * Y)
    out = [g.copy(), g.copy(), g.copy()]
    hw = lw / 2.0
    m = np.array([0, 1, 2, 3], dtype=np.float64)
    off = (2.0 * m + 1.0) / 8.0
    ok_all, _ = valid_of(*S)
    for cy in range(h // n):
        for cx in range(wd // n):
            ys, xs = slice(cy * n, cy * n + n), slice(cx * n, cx * n + n)
            okc = ok_all[ys, xs]
            cnt = int(okc.sum())
            if cnt == 0:
                continue
            mean = []
            for comp in range(4):
                acc = 0.0
                for v in S[comp][ys, xs][okc].tolist():  # row-major, left to right (20.2)
                    acc += v
                mean.append(acc / cnt)
            s0, s1, s2, s3 = mean
            if not (all(math.isfinite(x) for x in mean) and s0 > 0):
                continue
            p = math.sqrt((s1 * s1 + s2 * s2) + s3 * s3)
            l = math.sqrt(s1 * s1 + s2 * s2)
            if not (math.isfinite(p) and p > 0):
                continue
            a = min(p / s0, 1.0) * ((n - lw) / 2.0)
            if not a >= hw:
                continue
            b = a * (abs(s3) / (p + l))
            if l > 0:
                c2 = s1 / l
                cp, sp = math.sqrt(max(0.0, (1.0 + c2) / 2.0)), math.sqrt(max(0.0, (1.0 - c2) / 2.0))
                if s2 < 0:
                    sp = -sp
            else:
                cp, sp = 1.0, 0.0
            col = (0.0, 0.0, 1.0) if s3 > 0 else (1.0, 1.0, 0.0) if s3 < 0 else (1.0, 1.0, 1.0)
            # samples (20.5): axes (y, x, q, m)
            px = np.arange(n, dtype=np.float64)
            dx = (px[None, :, None, None] + off[None, None, None, :]) - n / 2.0
            dy = n / 2.0 - (px[:, None, None, None] + off[None, None, :, None])
            dx, dy = np.broadcast_to(dx, (n, n, 4, 4)), np.broadcast_to(dy, (n, n, 4, 4))
            u = dx * cp + dy * sp
            v = dy * cp - dx * sp
            ao, bo, ai, bi = a + hw, b + hw, a - hw, b - hw
            hit = ((u / ao) * (u / ao) + (v / bo) * (v / bo)) <= 1.0
            if ai > 0 and bi > 0:
                hit &= ((u / ai) * (u / ai) + (v / bi) * (v / bi)) > 1.0
            alpha = hit.sum(axis=(2, 3)) / 16.0
            for ch in range(3):
                gb = g[ys, xs]
                out[ch][ys, xs] = np.where(alpha > 0, (1.0 - alpha) * gb + alpha * col[ch], gb)
    return out


def parse_token(tok):
    """spec 13.4 token -> ('filter', filt, theta, sweep) or ('mode', mode)."""
    if tok == "intensity":
        return ("filter", "none", 0.0, 0)
    if tok.startswith("polariser.linear."):
        return ("filter", "linear", float(tok[len("polariser.linear."):]), 0)
    if tok == "polariser.circular.right":
        return ("filter", "right", 0.0, 0)
    if tok == "polariser.circular.left":
        return ("filter", "left", 0.0, 0)
    if tok.startswith("polariser.sweep."):
        return ("filter", "linear", 0.0, int(tok[len("polariser.sweep."):]))
    if tok in ("dop-spread", "aolp-spread"):
        return ("spread", tok)
    if tok.startswith("glyphs."):
        _, n, wtxt = tok.split(".", 2)
        return ("glyphs", int(n), float(wtxt))
    if tok.startswith("per-channel."):
        return ("sheet", tok[len("per-channel."):])
    return ("mode", tok)


def sheet_geometry(n, w, h):
    """(19.1): columns = the least c with c*c >= n, rows = ceil(n / c); tile i at column i mod c, row
    floor(i / c); a tile is the label strip (SHEET_LABEL rows) over the w x h plot; SHEET_GUTTER black
    pixels between tiles. Returns (sheet width, sheet height, [(x0, y0) of each tile's strip])."""
    cols = 1
    while cols * cols < n:
        cols += 1
    rows = (n + cols - 1) // cols
    tw, th = w + SHEET_GUTTER, h + SHEET_LABEL + SHEET_GUTTER
    return cols * tw - SHEET_GUTTER, rows * th - SHEET_GUTTER, [((i % cols) * tw, (i // cols) * th) for i in range(n)]


def encode(v):
    v = clamp01(v)
    with np.errstate(all="ignore"):
        e = np.where(v <= 0.0031308, 12.92 * v, 1.055 * np.power(v, 1 / 2.4) - 0.055)
    return np.floor(255 * e + 0.5).astype(np.uint8)


def png_bytes(rgb, text):
    h, w, _ = rgb.shape

    def chunk(t, body):
        return struct.pack(">I", len(body)) + t + body + struct.pack(">I", zlib.crc32(t + body) & 0xFFFFFFFF)
    raw = np.zeros((h, 1 + 3 * w), dtype=np.uint8)
    raw[:, 1:] = rgb.reshape(h, 3 * w)
    parts = [b"\x89PNG\r\n\x1a\n", chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)),
             chunk(b"sRGB", b"\x00"), chunk(b"gAMA", struct.pack(">I", 45455)),
             chunk(b"cHRM", struct.pack(">8I", 31270, 32900, 64000, 33000, 30000, 60000, 15000, 6000))]
    for k, v in text:
        parts.append(chunk(b"tEXt", k.encode("latin-1") + b"\x00" + v.encode("latin-1")))
    parts.append(chunk(b"IDAT", zlib.compress(raw.tobytes(), 6)))
    parts.append(chunk(b"IEND", b""))
    return b"".join(parts)


def write_atomic(path, data):
    # Not fsynced: the runner reads the file at once, and a crash loses only a test output.
    tool_output.write_atomic(path, data, sync=False)


def main(argv):
    ap = argparse.ArgumentParser(prog="independent.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("--mode")
    ap.add_argument("--overlay", choices=("none", "direct", "luminance"))
    ap.add_argument("--exposure", default="1")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--channel")
    g.add_argument("--band")
    ap.add_argument("--layer")
    ap.add_argument("--part")
    ap.add_argument("--handedness", choices=("left", "right"))
    ap.add_argument("--break", dest="brk", choices=("alpha-once", "swap-chirality"))
    ap.add_argument("--cache")
    ap.add_argument("-o", "--output")
    ap.add_argument("--outdir")
    ap.add_argument("--outputs")
    ap.add_argument("input")
    # camera input (spec Appendix E; conformance/adapters/independent_camera.py)
    ap.add_argument("--camera", choices=("sony-mono", "sony-rgb"))
    ap.add_argument("--angles")
    ap.add_argument("--qwp")
    ap.add_argument("--bits", type=int)
    ap.add_argument("--black", type=int)
    ap.add_argument("more_inputs", nargs="*", help="--angles: the other exposures")
    a = ap.parse_args(argv)
    if a.outdir is not None:
        if a.output is not None or a.mode is not None or a.overlay is not None or a.cache is not None:
            ap.error("--outdir takes --outputs instead of -o, --mode, --overlay and --cache")
        wanted = []
        for n in (a.outputs or "").split(","):
            m, _, o = n.rpartition("-")
            if not valid_output(m, o):
                ap.error("--outputs: %r is not <mode>-<overlay>" % n)
            if (m, o) not in wanted:
                wanted.append((m, o))
    else:
        if a.output is None or a.mode is None or a.outputs is not None:
            ap.error("give --mode and -o OUT.png (or --outdir and --outputs)")
        if a.overlay is None:
            a.overlay = "none"
        if not valid_output(a.mode, a.overlay):
            ap.error("--mode %r with --overlay %r: not a mode of spec 7 or 13.4" % (a.mode, a.overlay))
        wanted = [(a.mode, a.overlay)]
    key = None
    if a.cache is not None:
        key = cache_key(a)
        if key is None:
            print("independent.py: %s: cannot read the input" % a.input, file=sys.stderr)
            return 2
        hit = os.path.join(a.cache, key, "%s-%s.png" % (a.mode, a.overlay))
        if os.path.isfile(hit):
            try:
                with open(hit, "rb") as f:
                    write_atomic(a.output, f.read())
            except OSError as e:
                print("independent.py: %s: %s" % (a.output, e.strerror or e), file=sys.stderr)
                return 4
            return 0
    global np
    import numpy
    np = numpy
    auto = a.exposure == "auto"
    if not auto:
        try:
            k = float(a.exposure)
        except ValueError:
            k = math.nan
        if not (math.isfinite(k) and k > 0):
            print("independent.py: bad exposure %r" % a.exposure, file=sys.stderr)
            return 1
    band = None
    if a.band is not None:
        m = re.match(r"^\s*([^-]+(?:[eE]-[0-9]+)?)-(.+)$", a.band)
        try:
            band = (float(m.group(1)), float(m.group(2)))
        except (AttributeError, ValueError):
            print("independent.py: bad band %r (want A-B in nm)" % a.band, file=sys.stderr)
            return 1
    if a.output is not None and os.path.abspath(a.output) == os.path.abspath(a.input):
        print("independent.py: %s: output would overwrite the input" % a.output, file=sys.stderr)
        return 2
    try:
        if a.camera or a.angles:
            sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
            import independent_camera as cam
            try:
                angles = [float(t) for t in a.angles.split(",")] if a.angles else None
                qwp = [float(t) for t in a.qwp.split(",")] if a.qwp else []
                chans, w, h, hand, chroma = cam.read_camera(a.camera, angles, [a.input] + a.more_inputs,
                                                            a.bits, a.black, qwp)
            except (cam.CameraError, ValueError) as e:
                raise InputError(str(e))
        else:
            chans, w, h, hand, chroma = read_exr(a.input, a.part)
        L = build_layout(list(chans), a.layer)
        if a.handedness is not None:
            hand = a.handedness
        if hand is None or hand == "right":
            hsign = 1.0
        elif hand == "left":
            hsign = -1.0
        else:
            raise InputError("bad polarisationHandedness %r" % hand)
        red = "channel" if a.channel is not None else ("band" if band is not None else "mean")
        if red == "channel" and a.channel == "":
            raise InputError("empty channel name")
        wts, cw, red_text = weights(L, red, a.channel, band, chroma)
        if auto:
            # R8 needs Y: render once to get it (the grey weights only)
            Y = None
            yacc = np.zeros((h, w))
            with np.errstate(all="ignore"):
                for i, key in enumerate(L.keys):
                    if cw[i] != 0:
                        yacc = yacc + cw[i] * chans[L.comps[0][key]].astype(np.float64)
                Y = (yacc / sum_lr(cw)).ravel()
            sel = Y[np.isfinite(Y) & (Y > 0)]
            if sel.size == 0:
                k = 1.0
            else:
                s = 0.0
                for v in np.log(sel).tolist():
                    s += v
                k = 0.18 / math.exp(s / sel.size)
        todo = list(wanted)
        if key is not None:
            todo += [(m, o) for m in MODES for o in OVERLAYS if (m, o) != (a.mode, a.overlay)]
        pngs = {}

        def plot(mode, overlay, wts):
            """The float planes of one plot (modes 1-5, s1..s3, glyphs) with reduction weights wts."""
            tok = parse_token(mode)
            if tok[0] == "glyphs":
                n, lw = tok[1], tok[2]
                if not (2 <= n <= 4096 and 0 < lw < n):
                    raise InputError("bad glyph cell %d or line width %r" % (n, lw))
                return render_glyphs(channel_vectors(chans, L, hsign), wts, cw, n, lw, k)
            return render(chans, L, wts, cw, hsign, mode, overlay, k, a.brk)[0]
        for mode, overlay in todo:
            tok = parse_token(mode)
            extra = []
            if tok[0] == "sheet":  # spec 19.1: one tile per channel, CHANNEL reduction of channel i
                if red != "mean":
                    raise InputError("the per-channel sheet renders every channel: no --channel or --band")
                inner = tok[1]
                sw, sh, pos = sheet_geometry(len(L.keys), w, h)
                out = [np.zeros((sh, sw)) for _ in range(3)]
                for i, (x0, y0) in enumerate(pos):
                    wi = [1.0 if j == i else 0.0 for j in range(len(L.keys))]
                    tile = plot(inner, overlay, wi)
                    for q in range(3):  # the label strip stays black here (its content is not compared)
                        out[q][y0 + SHEET_LABEL:y0 + SHEET_LABEL + h, x0:x0 + w] = tile[q]
                pmode = parse_token(inner)[0] == "glyphs" and "glyphs" or inner.split(".")[0]
                extra = [("polvis:content", "per-channel")]
                rgb = np.stack([encode(o) for o in out], axis=-1)
                text = [("polvis:spec", VERSION), ("polvis:content", "per-channel"), ("polvis:mode", pmode),
                        ("polvis:overlay", "glyphs" if pmode == "glyphs" else overlay),
                        ("polvis:exposure", "%.17g" % k), ("polvis:exposure-rule", "auto" if auto else "explicit"),
                        ("polvis:reduction", "per-channel"), ("polvis:layout", L.kind),
                        ("Software", "polvis-independent.py %s" % VERSION)]
                pngs[(mode, overlay)] = png_bytes(rgb, text)
                continue
            if tok[0] == "filter":
                _, filt, theta, sweep = tok
                if sweep:  # spec 16.8: tiles theta_j = (j * 180) / N side by side
                    tiles = [render_filter(chans, L, cw, hsign, "linear", (j * 180.0) / sweep, k)
                             for j in range(sweep)]
                    out = [np.concatenate([t[q] for t in tiles], axis=1) for q in range(3)]
                    extra = [("polvis:filter", "sweep:%d" % sweep)]
                else:
                    out = render_filter(chans, L, cw, hsign, filt, theta, k)
                    extra = [("polvis:filter", {"none": "none", "linear": "linear:%.17g" % theta,
                                                 "right": "circular:right", "left": "circular:left"}[filt])]
                pmode = "intensity" if filt == "none" else "polariser"
            elif tok[0] == "spread":  # spec 19.4
                out = render_spread(channel_vectors(chans, L, hsign), wts, cw, tok[1], overlay, k)
                pmode = tok[1]
            elif tok[0] == "glyphs":  # spec 20
                n, lw = tok[1], tok[2]
                if not (2 <= n <= 4096 and 0 < lw < n):
                    raise InputError("bad glyph cell %d or line width %r" % (n, lw))
                out = render_glyphs(channel_vectors(chans, L, hsign), wts, cw, n, lw, k)
                pmode = "glyphs"
                extra = [("polvis:cell", "%d" % n), ("polvis:line-width", "%.17g" % lw)]
            else:
                out, _ = render(chans, L, wts, cw, hsign, mode, overlay, k, a.brk)
                pmode = mode.split(".")[0]
                if mode[:1] == "s" and mode[1:2] in "123" and len(mode) >= 2 and mode != "sanity":
                    extra = [("polvis:component", "raw" if mode.endswith(".raw") else "normalised")]
            rgb = np.stack([encode(o) for o in out], axis=-1)
            text = [("polvis:spec", VERSION), ("polvis:mode", pmode), ("polvis:overlay", "glyphs" if pmode == "glyphs" else overlay),
                    ("polvis:exposure", "%.17g" % k), ("polvis:exposure-rule", "auto" if auto else "explicit"),
                    ("polvis:reduction", red_text), ("polvis:layout", L.kind)] + extra + [
                    ("Software", "polvis-independent.py %s" % VERSION)]
            pngs[(mode, overlay)] = png_bytes(rgb, text)
    except InputError as e:
        print("independent.py: %s: %s" % (a.input, e), file=sys.stderr)
        return 2
    if a.outdir is not None:
        done = []
        for m, o in wanted:
            path = os.path.join(a.outdir, "%s-%s.png" % (m, o))
            try:
                write_atomic(path, pngs[(m, o)])
            except OSError as e:
                print("independent.py: %s: %s" % (path, e.strerror or e), file=sys.stderr)
                for d in done:  # all or nothing
                    try:
                        os.unlink(d)
                    except OSError:
                        pass
                return 4
            done.append(path)
        return 0
    try:
        write_atomic(a.output, pngs[(a.mode, a.overlay)])
    except OSError as e:
        print("independent.py: %s: %s" % (a.output, e.strerror or e), file=sys.stderr)
        return 4
    if key is not None:
        store_cache(a.cache, key, pngs)
    return 0


MODES = ("dop", "top", "plane", "chirality", "sanity")
OVERLAYS = ("none", "direct", "luminance")


def valid_output(m, o):
    """A 1.0 mode with any overlay, or a spec 13.4 token (filter images: overlay none only)."""
    if o not in OVERLAYS:
        return False
    if m in MODES:
        return True
    if m is not None and SHEET_RE.match(m):
        return valid_output(m[len("per-channel."):], o)
    if m is None or not EXT_TOKEN_RE.match(m):
        return False
    if m in ("dop-spread", "aolp-spread"):
        return True
    return o == "none" or m.startswith("s")


def cache_key(a):
    import hashlib
    h = hashlib.sha256()
    try:
        with open(a.input, "rb") as f:
            h.update(f.read())
        with open(os.path.abspath(__file__), "rb") as f:
            h.update(f.read())
    except OSError:
        return None
    opts = (a.exposure, a.channel, a.band, a.layer, a.part, a.handedness, a.brk)
    h.update(repr(opts).encode())
    return h.hexdigest()[:32]


def store_cache(cache, key, pngs):
    """Stores every output under cache/key (a temp dir renamed into place; a lost race is fine)."""
    try:
        os.makedirs(cache, exist_ok=True)
        if os.path.isdir(os.path.join(cache, key)):
            return
        with tool_output.atomic_dir(os.path.join(cache, key)) as tmp:
            for (m, o), data in pngs.items():
                with open(os.path.join(tmp, "%s-%s.png" % (m, o)), "wb") as f:
                    f.write(data)
    except OSError:
        pass


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
