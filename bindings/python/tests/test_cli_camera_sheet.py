"""python -m polvis with camera input (spec Appendix E: --camera, --angles, --qwp, --bits, --black) and
--per-channel (spec 19.1), and polvis.per_channel / polvis.png.read_gray.

Expected values come from the field the mosaic is made from (a constant field is recovered exactly by
(E-4), so its plots equal the field's own plots), from the CHANNEL reductions rendered on their own and
from the sheet geometry of 19.1; never from the code under test's own output."""
from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest

import polvis
from polvis import png
from polvis.__main__ import main

from conftest import read_png

SENSOR = np.array([[90, 45], [135, 0]])  # (E-1)
CS = {0: (1.0, 0.0), 45: (0.0, 1.0), 90: (-1.0, 0.0), 135: (0.0, -1.0)}


def gray_png(path, codes, depth=16, filt=0):
    h, w = codes.shape
    bpp = depth // 8
    raw = bytearray()
    for y in range(h):
        line = b"".join(struct.pack(">H", int(v)) if depth == 16 else bytes([int(v)]) for v in codes[y])
        if filt == 1:
            line = bytes((line[i] - (line[i - bpp] if i >= bpp else 0)) & 255 for i in range(len(line)))
        raw += bytes([filt]) + line

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, 0, 0, 0, 0)) +
                     chunk(b"IDAT", zlib.compress(bytes(raw))) + chunk(b"IEND", b""))


def constant_mosaic(s, h, w):
    y, x = np.mgrid[0:h, 0:w]
    ang = SENSOR[y % 2, x % 2]
    out = np.zeros((h, w))
    for t, (c, sn) in CS.items():
        out = np.where(ang == t, 0.5 * (s[0] + s[1] * c + s[2] * sn), out)
    return np.floor(out * 65535 + 0.5).astype(np.uint16)


@pytest.mark.parametrize("filt", [0, 1])
def test_read_gray_16_and_8_bit(tmp_path, filt) -> None:
    c16 = (np.arange(15).reshape(3, 5) * 4000).astype(np.uint16)
    gray_png(tmp_path / "a.png", c16, 16, filt)
    got = png.read_gray(str(tmp_path / "a.png"))
    assert got.dtype == np.uint16 and np.array_equal(got, c16)
    c8 = (np.arange(6).reshape(2, 3) * 40).astype(np.uint8)
    gray_png(tmp_path / "b.png", c8, 8, filt)
    assert np.array_equal(png.read_gray(str(tmp_path / "b.png")), c8)
    (tmp_path / "c.png").write_bytes(b"not a png")
    with pytest.raises(ValueError, match="not a PNG"):
        png.read_gray(str(tmp_path / "c.png"))


def test_cli_camera_mosaic_plots_equal_the_fields(tmp_path) -> None:
    s = (0.8, 0.25, -0.2)
    codes = constant_mosaic(s, 6, 8)
    gray_png(tmp_path / "raw.png", codes)
    assert main(["--camera", "sony-mono", str(tmp_path / "raw.png"), "--mode", "plane", "--overlay", "direct",
                 "-o", str(tmp_path / "p.png")]) == 0
    # the field itself: the intensities of the codes through (E-8) (exact for a constant field, E.4)
    i = [codes[1, 1], codes[0, 1], codes[0, 0], codes[1, 0]]  # 0, 45, 90, 135
    i = [v / 65535.0 for v in i]
    field = {"S0": np.full((6, 8), 0.5 * i[0] + 0.5 * i[1] + 0.5 * i[2] + 0.5 * i[3], np.float32),
             "S1": np.full((6, 8), i[0] - i[2], np.float32), "S2": np.full((6, 8), i[1] - i[3], np.float32)}
    want = polvis.visualise(field, "plane", "direct")
    assert np.array_equal(read_png(tmp_path / "p.png")[0], want)


def test_cli_camera_usage_and_input_errors(tmp_path, capsys) -> None:
    gray_png(tmp_path / "raw.png", constant_mosaic((0.5, 0.1, 0.1), 4, 4))
    r = str(tmp_path / "raw.png")
    o = str(tmp_path / "o.png")
    assert main(["--camera", "sony-mono", "--angles", "0,60,120", r, "-o", o]) == 1
    assert main(["--bits", "12", r, "-o", o]) == 1
    assert main(["--angles", "0,60,120", r, r, "-o", o]) == 1  # 3 angles, 2 files
    assert main(["--camera", "sony-mono", "--bits", "12", r, "-o", o]) == 2  # a code above 4095
    assert "above" in capsys.readouterr().err
    assert not (tmp_path / "o.png").exists()


def test_per_channel_tiles_are_the_channel_reductions() -> None:
    rng = np.random.default_rng(7)
    ch = {}
    for c in "RGB":
        s0 = rng.uniform(0.3, 1.0, (4, 5))
        ch["S0." + c] = s0.astype(np.float32)
        for k in (1, 2, 3):
            ch["S%d.%s" % (k, c)] = (s0 * rng.uniform(-0.5, 0.5, (4, 5))).astype(np.float32)
    sheet = polvis.per_channel(ch, "top", "luminance", 1.3)
    sw, sh, pos = polvis.sheet_layout(3, 5, 4)
    assert sheet.shape == (sh, sw, 3) == (2 * (4 + 18) - 4, 2 * (5 + 4) - 4, 3)
    mask = np.zeros(sheet.shape[:2], bool)
    for (x0, y0), c in zip(pos, "RGB"):
        tile = polvis.visualise(ch, "top", "luminance", 1.3, ("channel", c))
        assert np.array_equal(sheet[y0 + 14:y0 + 18, x0:x0 + 5], tile)
        mask[y0 + 14:y0 + 18, x0:x0 + 5] = True
    assert not sheet[~mask].any()  # strips, gutters and the empty cell are black


def test_cli_per_channel(tmp_path) -> None:
    ch = {"S0.R": np.ones((3, 4), np.float32), "S1.R": np.full((3, 4), 0.5, np.float32),
          "S0.G": np.ones((3, 4), np.float32), "S1.G": np.zeros((3, 4), np.float32),
          "S0.B": np.ones((3, 4), np.float32), "S1.B": np.full((3, 4), -0.5, np.float32)}
    import OpenEXR
    exr = tmp_path / "in.exr"
    OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}, {**ch, "S2.R": np.zeros((3, 4), np.float32), "S2.G": np.zeros((3, 4), np.float32),
                    "S2.B": np.zeros((3, 4), np.float32)}).write(str(exr))
    assert main([str(exr), "--per-channel", "--mode", "dop", "-o", str(tmp_path / "s.png")]) == 0
    assert main([str(exr), "--per-channel", "--mode", "dop", "--channel", "R", "-o", str(tmp_path / "t.png")]) == 1
    assert main([str(exr), "--per-channel", "--mode", "intensity", "-o", str(tmp_path / "t.png")]) == 1
