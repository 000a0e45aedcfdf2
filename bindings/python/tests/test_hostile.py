"""Hostile arguments (issue 12, item 7): every bad argument is a TypeError or ValueError with a message
naming it, never OverflowError, UnicodeEncodeError or another exception; the exposure range is
polvis-c's; the PNG writer writes only valid text chunks.

Expected values come from the PNG specification (11.3.4.2: keywords), spec 11 (values as UTF-8
bytes, as polvis-c writes them), from the C library's
strtod rule that polvis-c applies to --exposure (ERANGE on overflow and on underflow into the
subnormals; every subnormal refused, the exact hexadecimal ones too), and from polvis-c itself for the
cross-check.
"""
from __future__ import annotations

import struct
import subprocess
import sys
import zlib
from typing import List, Tuple

import numpy as np
import pytest

import polvis
from polvis import png

DBL_MIN = 2.2250738585072014e-308          # smallest normal binary64
DBL_MAX = 1.7976931348623157e308
LARGEST_SUBNORMAL = 2.2250738585072009e-308
HUGE = 10 ** 400                           # float(HUGE) raises OverflowError

MONO = np.zeros((2, 3, 4), np.float32)
MONO[..., 0] = 1.0
MONO[..., 1] = 0.5
RGB = np.zeros((2, 3, 3, 4), np.float32)
RGB[..., 0] = 1.0


def bad(exc, match, fn, *args, **kwargs):
    """fn(*args, **kwargs) raises exactly the plain exc (not a subclass such as UnicodeEncodeError)."""
    with pytest.raises(exc, match=match) as info:
        fn(*args, **kwargs)
    assert type(info.value) in (TypeError, ValueError), "%s: %s" % (type(info.value).__name__, info.value)
    return info.value


# ---- exposure: polvis-c's range ---------------------------------------------------------------------
@pytest.mark.parametrize("k", [HUGE, -HUGE, 2 ** 1024], ids=["10**400", "-10**400", "2**1024"])
def test_huge_int_exposure_is_a_value_error(k) -> None:
    bad(ValueError, "exposure is out of the binary64 range", polvis.visualise, MONO, exposure=k)
    bad(ValueError, "exposure", polvis.shade, np.zeros((1, 1, 5)), exposure=k)


@pytest.mark.parametrize("k", [5e-324, LARGEST_SUBNORMAL, 1e-310, np.float64(5e-324), np.longdouble(1e-320)])
def test_subnormal_exposure_refused_as_by_polvis_c(k) -> None:
    bad(ValueError, "subnormal", polvis.visualise, MONO, exposure=k)


@pytest.mark.parametrize("k", [DBL_MIN, DBL_MAX, 2 ** 1023, int(DBL_MAX), 1e-300,
                               np.float32(1e-45)])  # a float32 subnormal is a normal binary64
def test_exposure_range_ends_accepted(k) -> None:
    r = polvis.render(MONO, "dop", "direct", exposure=k)
    assert r.exposure == float(k)


def test_exposure_range_is_polvis_cs(polvis_c) -> None:
    """The binding accepts a float k exactly when polvis-c accepts --exposure '%.17g' % k."""
    ks = [5e-324, 1e-320, LARGEST_SUBNORMAL, DBL_MIN, 1e-300, 0.5, 1.0, 3.5, 1e300, DBL_MAX,
          float("inf"), float("nan"), 0.0, -0.0, -1.0]
    texts = [("%.17g" % k, k) for k in ks]
    # hexadecimal: strtod gives an exact subnormal (0x1p-1074) without ERANGE; polvis-c refuses it too
    texts += [(k.hex(), k) for k in ks if k == k and abs(k) != float("inf")]
    for text, k in texts:
        p = subprocess.run([str(polvis_c), "--exposure", text], capture_output=True, timeout=30)
        cli_ok = b"bad exposure" not in p.stderr
        try:
            polvis.render(MONO, exposure=k)
            py_ok = True
        except ValueError:
            py_ok = False
        assert py_ok == cli_ok, "exposure %s: binding %s, polvis-c %s (%r)" % (
            text, py_ok, cli_ok, p.stderr.decode(errors="replace"))


# ---- other numbers ------------------------------------------------------------------------------------
def test_huge_numbers_everywhere_are_value_errors() -> None:
    bad(ValueError, "band limits are out of the binary64 range", polvis.visualise, MONO,
        reduction=("band", HUGE, 600))
    bad(ValueError, "channel wavelength is out of the binary64 range", polvis.visualise, MONO,
        reduction=("channel", HUGE))
    bad(ValueError, "key grey", polvis.key, "dop", "direct", 64, HUGE)
    bad(ValueError, "chromaticities", polvis.visualise, RGB, layout="rgb", chromaticities=[HUGE] * 8)
    bad(ValueError, "wavelengths", polvis.visualise, RGB, layout="spectral", wavelengths=[500, HUGE, 600])
    bad(ValueError, "wavelengths must be numbers", polvis.visualise, RGB, layout="spectral",
        wavelengths=["a", "b", "c"])


# ---- text: lone surrogates and NUL ---------------------------------------------------------------------
def test_lone_surrogates_are_value_errors_naming_the_argument() -> None:
    s = "\udcff"
    bad(ValueError, "layer .* not valid Unicode", polvis.visualise, MONO, layer=s)
    bad(ValueError, "handedness .* not valid Unicode", polvis.visualise, MONO, handedness=s)
    bad(ValueError, "channel .* not valid Unicode", polvis.visualise, MONO, reduction="channel:" + s)
    bad(ValueError, "channel name .* not valid Unicode", polvis.parse_channel_name, "S0." + s)
    bad(ValueError, "channel name .* not valid Unicode", polvis.parse_channels, ["S0", "S1." + s])
    bad(ValueError, "channel name .* not valid Unicode", polvis.visualise, {"S0": MONO[..., 0], s: MONO[..., 1]})
    bad(ValueError, "NUL", polvis.visualise, MONO, reduction=("channel", "R\0"))


# ---- a sweep of hostile values over every argument ------------------------------------------------------
HOSTILE = [HUGE, -HUGE, 2 ** 64, float("nan"), float("inf"), 5e-324, True, None, "", "\0", "\udcff", "\u20ac",
           b"x", [], {}, object(), complex(1, 1), np.array([1.0, 2.0]), ("band", HUGE, 1), ("band", 1, "x"),
           ("channel", HUGE), ("channel", "\udcff"), "channel:\udcff", -1, 2 ** 31]
TARGETS = [
    (polvis.visualise, (MONO,), {}, ["mode", "overlay", "exposure", "reduction", "layout", "wavelengths",
                                    "handedness", "layer", "channels", "chromaticities", "threads",
                                    "channel_names"]),
    (polvis.visualise, (RGB,), {"layout": "spectral", "wavelengths": [500, 550, 600]}, ["wavelengths"]),
    (polvis.visualise, (RGB,), {"layout": "generic", "channels": ["a", "b", "c"]}, ["channels"]),
    (polvis.visualise, (RGB,), {"layout": "rgb"}, ["chromaticities"]),
    (polvis.auto_exposure, (MONO,), {}, ["reduction", "layer"]),
    (polvis.derived, (MONO,), {}, ["reduction"]),
    (polvis.key, (), {}, ["mode", "overlay", "size", "grey"]),
    (polvis.parse_channels, (["S0", "S1", "S2"],), {}, ["layer", "reduction"]),
    (polvis.shade, (np.zeros((2, 2, 5)),), {}, ["mode", "overlay", "exposure", "causes"]),
]


def test_sweep_only_type_value_or_polvis_errors() -> None:
    """PolvisError is the library's refusal of an argument the spec gives an error code (an unknown
    layer, a bad band, a handedness that is neither left nor right); anything else is TypeError or
    ValueError. Before issue 12, OverflowError and UnicodeEncodeError came out of this sweep."""
    wrong: List[str] = []
    for fn, args, base, names in TARGETS:
        for name in names:
            for v in HOSTILE:
                try:
                    fn(*args, **dict(base, **{name: v}))
                except polvis.PolvisError:
                    pass
                except (TypeError, ValueError) as e:
                    if type(e) not in (TypeError, ValueError):
                        wrong.append("%s(%s=%.40r): %s" % (fn.__name__, name, v, type(e).__name__))
                except Exception as e:  # noqa: BLE001 - that is what the test looks for
                    wrong.append("%s(%s=%.40r): %s: %s" % (fn.__name__, name, v, type(e).__name__, e))
    assert not wrong, "\n".join(wrong)


# ---- the PNG writer's text chunks ---------------------------------------------------------------------
def chunks(data: bytes) -> List[Tuple[bytes, bytes]]:
    """(type, body) of every chunk, CRCs checked (an independent reading of PNG 5.3)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    out, pos = [], 8
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        assert struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])[0] == zlib.crc32(kind + body) & 0xFFFFFFFF
        out.append((kind, body))
        pos += 12 + n
    return out


IMG = np.zeros((1, 1, 3), np.uint8)


@pytest.mark.parametrize("key, why", [
    ("", "0 bytes"), ("k" * 80, "80 bytes"), ("a\0b", "'\\\\x00'"), ("tab\there", "'\\\\t'"),
    ("nbsp\u00a0", "'\\\\xa0'"), (" lead", "leading"), ("trail ", "trailing"), ("two  spaces", "double space"),
    ("\u20ac", "not Latin-1"), ("\udcff", "not Latin-1")])
def test_invalid_keywords_refused(key, why) -> None:
    bad(ValueError, why, png.encode, IMG, [(key, "v")])


def test_valid_keywords_are_written() -> None:
    keys = ["k" * 79, "polvis:reduction", "Software", "caf\u00e9 au lait", "a b c", "~!", "\u00a1\u00ff"]
    data = png.encode(IMG, [(k, "v\nline 2") for k in keys])
    text = [(k, b) for k, b in chunks(data) if k in (b"tEXt", b"iTXt", b"zTXt")]
    assert text == [(b"tEXt", k.encode("latin-1") + b"\0v\nline 2") for k in keys]


def test_non_ascii_text_is_written_as_polvis_c_does() -> None:
    """Spec 11 (and polvis-c): a value is written as its UTF-8 bytes; '\u20ac' is E2 82 AC. Before issue
    12 the package raised UnicodeEncodeError here."""
    data = png.encode(IMG, [("polvis:reduction", "channel:\u20ac"), ("k", "\u65e5\u672c")])
    text = [(k, b) for k, b in chunks(data) if k in (b"tEXt", b"iTXt")]
    assert text == [(b"tEXt", b"polvis:reduction\0channel:\xe2\x82\xac"),
                    (b"tEXt", b"k\0\xe6\x97\xa5\xe6\x9c\xac")]


def test_bad_text_refused() -> None:
    bad(ValueError, "NUL", png.encode, IMG, [("k", "a\0b")])
    bad(ValueError, "not valid Unicode", png.encode, IMG, [("k", "\udcff")])
    bad(TypeError, "keyword must be a str", png.encode, IMG, [(b"k", "v")])
    bad(TypeError, "must be a str", png.encode, IMG, [("k", 5)])


def test_rendering_with_a_non_latin1_suffix_writes_its_png() -> None:
    """A generic channel suffix outside Latin-1 ends up in polvis:reduction (spec 4.6): the PNG of the
    rendering carries its UTF-8 bytes instead of raising UnicodeEncodeError."""
    r = polvis.render(RGB, layout="generic", channels=["\u20ac", "b", "c"], reduction=("channel", "\u20ac"))
    text = dict((b.split(b"\0", 1)[0], (k, b)) for k, b in chunks(r._repr_png_()) if k in (b"tEXt", b"iTXt"))
    assert text[b"polvis:reduction"] == (b"tEXt", b"polvis:reduction\0channel:\xe2\x82\xac")
    assert text[b"polvis:mode"] == (b"tEXt", b"polvis:mode\0dop")


@pytest.mark.parametrize("text", ["5e-324", "0x1p-1074", "0x0.fffffffffffffp-1022", "0x1p2000", "0x"])
def test_command_line_exposure(tmp_path, text) -> None:
    """`python -m polvis --exposure 5e-324` (or an exact hexadecimal subnormal, or a hexadecimal number
    beyond DBL_MAX) is a usage error, as in polvis-c."""
    p = subprocess.run([sys.executable, "-m", "polvis", "--exposure", text, "--mode", "dop",
                        str(tmp_path / "in.exr"), "-o", str(tmp_path / "out.png")],
                       capture_output=True, timeout=60)
    assert p.returncode == 1, p.stderr
    assert b"exposure" in p.stderr
    if "p-10" in text or "e-" in text:
        assert b"subnormal" in p.stderr, p.stderr
    assert not (tmp_path / "out.png").exists()


def test_command_line_hex_exposure_read_as_polvis_c(tmp_path) -> None:
    """A hexadecimal exposure that polvis-c takes (0x1p-1022 = DBL_MIN) is not a usage error: the run
    gets as far as the missing input (exit 2)."""
    p = subprocess.run([sys.executable, "-m", "polvis", "--exposure", "0x1p-1022", "--mode", "dop",
                        str(tmp_path / "in.exr"), "-o", str(tmp_path / "out.png")],
                       capture_output=True, timeout=60)
    assert p.returncode == 2, p.stderr
