#!/usr/bin/env python3
"""polanalyser_ref.py - the frozen polanalyser reference of spec E.9 (tests/data/polanalyser-ref/).

    polanalyser_ref.py write --out DIR [--compare REFDIR]   (needs numpy, polanalyser, opencv: `make polanalyser-ref`)
    polanalyser_ref.py mosaic sony-mono|sony-rgb            (stdlib: print the raw mosaic's codes as JSON)

`write` runs polanalyser's demosaicing, Stokes and AoLP on two synthetic 16-bit raw mosaics (sony-mono and
sony-rgb, 24 x 16, made here from known linear Stokes fields with the measurement model of spec E.6) and
writes DIR/polanalyser-3.0.0.json: the calls, the versions of polanalyser, OpenCV, numpy and Python, and
per mosaic the raw codes, polanalyser's demosaiced planes (its integer type), its Stokes vectors and its
AoLP, as little-endian arrays in base64 (so that the file is small and byte-stable: the same versions
write the same bytes; numpy's AVX-512 loops are switched off, NUMPY_OFF, so that the CPU does not
matter). With --compare it then compares the file byte for byte with REFDIR's (exit 1 if
they differ), as `make renders` does for the Mitsuba images.

The CLI test camera-polanalyser-frozen (tests/cli/test_camera_polanalyser.py, Python standard library only, no
network) reads the committed file and checks polvis-c against it with the relations of spec E.9, in every
clone; camera-polanalyser-relations runs polanalyser live when .venv has it.

`write` also writes DIR/polanalyser-3.0.0-colour.tsv (spec 1.2, 21.7 and 23.1): polanalyser's
applyColorToAoLP (saturation = value = 1, and value = DoLP) and cvtStokesToImax/Imin/Diffuse/Specular of a
synthetic grid of linear Stokes vectors (COLOUR_W x COLOUR_H, stored exactly), kept at least 1e-6 of a hue
step away from every step boundary so that the last bit of atan2 (numpy's SIMD and the C library's differ)
cannot change a hue. The unit test test_wheel (tests/unit/test_wheel.c, no polanalyser needed) reads it.
"""
import argparse
import base64
import hashlib
import json
import math
import os
import platform
import struct
import sys

W, H = 24, 16
FULL = 65535
SENSOR = ((90, 45), (135, 0))  # spec (E-1): [y & 1][x & 1]
REF_NAME = "polanalyser-3.0.0.json"
# numpy's AVX-512 loops (its dispatch targets X86_V4 and up) round arctan2 differently in the last bit from
# its AVX2 ones, which made the committed AoLP; with them off, `write` gives the same bytes on any x86 CPU.
NUMPY_OFF = "X86_V4 AVX512_ICL AVX512_SPR"
ANGLES = (0, 45, 90, 135)
CALLS = ["planes = polanalyser.demosaicing(raw, polanalyser.COLOR_PolarMono | COLOR_PolarRGB)  "
         "# 0, 45, 90, 135 degrees; uint16; colour planes B, G, R",
         "stokes = polanalyser.calcLinearStokes([p.astype(float64) / 65535 for p in planes], "
         "numpy.deg2rad([0, 45, 90, 135]))",
         "aolp = polanalyser.cvtStokesToAoLP(stokes)  # radians in [0, pi)"]
# the fields: S = (a, b cos(x/6), c sin(y/5 + x/9)) per colour (R, G, B; mono uses R's)
SC = ((0.8, 0.3, -0.2), (0.6, -0.1, 0.25), (0.4, 0.05, 0.15))


def field(x, y, c):
    a, b, d = SC[c]
    return a, b * math.cos(x / 6.0), d * math.sin(y / 5.0 + x / 9.0)


def intensity(s, t):
    """Spec (E-6) with the exact cos/sin of the sensor angles."""
    c, sn = {0: (1, 0), 45: (0, 1), 90: (-1, 0), 135: (0, -1)}[t]
    return 0.5 * (s[0] + s[1] * c + s[2] * sn)


def colour_of(mosaic, x, y):
    """Spec (E-2): the RGGB Bayer of 2 x 2 superpixels (0 R, 1 G, 2 B); mono: 0."""
    return (0, 1, 1, 2)[((y >> 1) & 1) * 2 + ((x >> 1) & 1)] if mosaic == "sony-rgb" else 0


def raw_codes(mosaic):
    """The raw mosaic, H rows of W 16-bit codes (row 0 at the top, spec E.1)."""
    return [[max(0, min(FULL, int(math.floor(intensity(field(x, y, colour_of(mosaic, x, y)),
                                                          SENSOR[y & 1][x & 1]) * FULL + 0.5))))
             for x in range(W)] for y in range(H)]


def pack(fmt, shape, values):
    """An array as {"dtype", "shape", "base64"}: little-endian, row-major."""
    return {"dtype": {"H": "<u2", "d": "<f8"}[fmt], "shape": list(shape),
            "base64": base64.b64encode(struct.pack("<%d%s" % (len(values), fmt), *values)).decode("ascii")}


def unpack(a):
    """The flat list of values of a pack()ed array (standard library only)."""
    fmt = {"<u2": "H", "<f8": "d"}[a["dtype"]]
    data = base64.b64decode(a["base64"])
    n = len(data) // struct.calcsize(fmt)
    if n != math.prod(a["shape"]):
        raise ValueError("array of shape %s holds %d values" % (a["shape"], n))
    return list(struct.unpack("<%d%s" % (n, fmt), data))


def load(path):
    """The committed reference as a dict; each mosaic's arrays unpacked to flat lists."""
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    for m in doc["mosaics"].values():
        for k in ("raw", "planes", "stokes", "aolp"):
            m[k + "_shape"] = m[k]["shape"]
            m[k] = unpack(m[k])
    return doc


def write(out):
    import importlib.metadata as md

    import numpy as np
    import polanalyser as pa
    doc = {"what": "polanalyser's demosaicing, Stokes and AoLP of two synthetic 16-bit raw mosaics (spec E.9): the "
                   "frozen reference of the CLI test camera-polanalyser-frozen",
           "generator": "tests/cli/polanalyser_ref.py write (make polanalyser-ref)",
           "versions": {"polanalyser": md.version("polanalyser"),
                        "opencv-python-headless": md.version("opencv-python-headless"),
                        "numpy": np.__version__, "python": platform.python_version()},
           "calls": CALLS,
           "field": "S = (a, b cos(x/6), c sin(y/5 + x/9)), (a, b, c) = %s for R, G, B (mono: R's); codes "
                    "floor(I * 65535 + 0.5) of (E-6) at the sensor angle (E-1)" % (SC,),
           "mosaics": {}}
    for mosaic in ("sony-mono", "sony-rgb"):
        codes = raw_codes(mosaic)
        raw = np.array(codes, dtype=np.uint16)
        planes = pa.demosaicing(raw, pa.COLOR_PolarRGB if mosaic == "sony-rgb" else pa.COLOR_PolarMono)
        planes = np.stack(planes, -1)  # H x W x 4 (mono) or H x W x 3 (B, G, R) x 4
        if planes.dtype != np.uint16:
            raise SystemExit("polanalyser_ref.py: demosaicing returned %s, expected uint16" % planes.dtype)
        stokes = pa.calcLinearStokes([planes[..., i].astype(np.float64) / FULL for i in range(4)],
                                     np.deg2rad(list(ANGLES)))
        aolp = pa.cvtStokesToAoLP(stokes)
        doc["mosaics"][mosaic] = {
            "width": W, "height": H,
            "raw": pack("H", (H, W), [v for row in codes for v in row]),
            "planes": pack("H", planes.shape, [int(v) for v in planes.ravel()]),
            "stokes": pack("d", stokes.shape, [float(v) for v in np.asarray(stokes, dtype=np.float64).ravel()]),
            "aolp": pack("d", aolp.shape, [float(v) for v in np.asarray(aolp, dtype=np.float64).ravel()])}
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, REF_NAME)
    text = json.dumps(doc, indent=1, sort_keys=True) + "\n"
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    print("polanalyser_ref.py: wrote %s (%d bytes, sha256 %s)" % (path, len(text), hashlib.sha256(text.encode()).hexdigest()))
    return path


COLOUR_NAME = "polanalyser-3.0.0-colour.tsv"
COLOUR_W, COLOUR_H = 40, 30


def colour_stokes():
    """The grid of the colour reference: (S0, S1, S2) per pixel, row-major (exact binary64 values: a few
    correctly rounded operations); a pixel whose mod(atan2(S2, S1) / 2, pi) / pi * 179 lies within 1e-6 of
    an integer (a hue step boundary) gets S2 + 1/1024 instead."""
    out = []
    for y in range(COLOUR_H):
        for x in range(COLOUR_W):
            s0 = 0.5 + (x + y) % 4 / 4.0
            s1 = (x - 19.5) / 20.0 * s0
            s2 = (y - 14.25) / 15.0 * s0
            a = math.fmod(0.5 * math.atan2(s2, s1) + math.pi, math.pi) / math.pi * 179.0
            if abs(a - round(a)) < 1e-6:
                s2 = s2 + 1.0 / 1024.0
            out.append((s0, s1, s2))
    return out


def write_colour(out):
    """polanalyser-3.0.0-colour.tsv: one line per pixel, S0 S1 S2 (repr), the B G R codes of
    applyColorToAoLP(aolp), those with value = DoLP, and Imax Imin Diffuse Specular (repr)."""
    import importlib.metadata as md

    import numpy as np
    import polanalyser as pa
    st = np.array(colour_stokes(), dtype=np.float64).reshape(COLOUR_H, COLOUR_W, 3)
    aolp, dolp = pa.cvtStokesToAoLP(st), pa.cvtStokesToDoLP(st)
    hue = pa.applyColorToAoLP(aolp)
    hue_v = pa.applyColorToAoLP(aolp, value=dolp)
    maps = [pa.cvtStokesToImax(st), pa.cvtStokesToImin(st), pa.cvtStokesToDiffuse(st), pa.cvtStokesToSpecular(st)]
    lines = ["# polanalyser %s (opencv-python-headless %s, numpy %s): applyColorToAoLP and cvtStokesToImax/Imin/"
             "Diffuse/Specular of a %d x %d grid of linear Stokes vectors (spec 1.2, 21.7 and 23.1); written by "
             "tests/cli/polanalyser_ref.py write (make polanalyser-ref)." % (
                 md.version("polanalyser"), md.version("opencv-python-headless"), np.__version__, COLOUR_W, COLOUR_H),
             "# columns: S0 S1 S2 | B G R of applyColorToAoLP(aolp) | B G R with value=DoLP | Imax Imin Diffuse Specular"]
    for y in range(COLOUR_H):
        for x in range(COLOUR_W):
            vals = [repr(float(v)) for v in st[y, x]] + [str(int(v)) for v in hue[y, x]] + \
                   [str(int(v)) for v in hue_v[y, x]] + [repr(float(m[y, x])) for m in maps]
            lines.append("\t".join(vals))
    path = os.path.join(out, COLOUR_NAME)
    text = "\n".join(lines) + "\n"
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    print("polanalyser_ref.py: wrote %s (%d bytes, sha256 %s)" % (path, len(text), hashlib.sha256(text.encode()).hexdigest()))
    return path


def compare(path, ref):
    """Byte-for-byte comparison of one written file with the committed one; prints the verdict."""
    same = os.path.isfile(ref) and open(ref, "rb").read() == open(path, "rb").read()
    print("polanalyser_ref.py: %s %s the committed %s" % (path, "is byte-identical to" if same else "DIFFERS from", ref))
    return same


def main(argv):
    ap = argparse.ArgumentParser(prog="polanalyser_ref.py", description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("write")
    p.add_argument("--out", required=True)
    p.add_argument("--compare", help="the committed directory to compare the new file with (byte for byte)")
    p = sub.add_parser("mosaic")
    p.add_argument("mosaic", choices=("sony-mono", "sony-rgb"))
    a = ap.parse_args(argv)
    if a.cmd == "mosaic":
        print(json.dumps(raw_codes(a.mosaic)))
        return 0
    if "numpy" in sys.modules:
        raise SystemExit("polanalyser_ref.py: numpy was imported before NPY_DISABLE_CPU_FEATURES was set")
    os.environ["NPY_DISABLE_CPU_FEATURES"] = NUMPY_OFF  # read when numpy is imported (in write)
    path = write(a.out)
    cpath = write_colour(a.out)
    if a.compare:
        same = compare(path, os.path.join(a.compare, REF_NAME))
        same = compare(cpath, os.path.join(a.compare, COLOUR_NAME)) and same
        if not same:
            print("polanalyser_ref.py: if the versions changed on purpose, copy it over and say so in the commit")
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
