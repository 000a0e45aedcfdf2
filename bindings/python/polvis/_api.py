"""The public Python API over libpolvis (implementation; import from :mod:`polvis`)."""
from __future__ import annotations

import ctypes
import math
import re
import sys
from concurrent.futures import ThreadPoolExecutor
from ctypes import POINTER, byref, c_char_p, c_double, c_float, c_int64, c_uint8, c_uint32
from dataclasses import dataclass
from typing import (Any, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union)

import numpy as np

from . import _lib
from . import png as _png
from ._lib import lib, text

__all__ = [
    "PolvisError", "Layout", "ChannelName", "Rendering", "visualise", "render", "sanity",
    "auto_exposure", "reduce", "causes", "shade", "parse_channels", "parse_channel_name",
    "library_version", "library_path", "MODES", "OVERLAYS", "LAYOUTS", "SANITY_CAUSES", "derived",
    "DerivedMaps", "key", "KEY_GREY", "KEY_SANITY_ITEMS", "COMPONENT_MODES", "polariser", "intensity",
    "parse_filter",
]

#: Mode names (spec R10), in the order of their C values 1..5.
MODES: Tuple[str, ...] = ("dop", "top", "plane", "chirality", "sanity")
#: Stokes component plots (spec 1.1, section 17), C values 6..8; accepted wherever a mode is.
COMPONENT_MODES: Tuple[str, ...] = ("s1", "s2", "s3")
_ALL_MODES: Tuple[str, ...] = MODES + COMPONENT_MODES
#: Overlay names (spec R11), in the order of their C values 0..2.
OVERLAYS: Tuple[str, ...] = ("none", "direct", "luminance")
#: Layout kinds (spec R3), in the order of their C values 1..5.
LAYOUTS: Tuple[str, ...] = ("mono", "rgb", "xyz", "spectral", "generic")
#: Sanity causes (spec R12), indexed by their C value 0..4: the keys of :func:`sanity`'s result.
SANITY_CAUSES: Tuple[str, ...] = ("clean", "dop", "s0-zero", "s0-negative", "nonfinite")

StokesInput = Union[np.ndarray, Mapping[str, Any]]
Reduction = Union[str, Tuple[Any, ...], None]
Exposure = Union[float, int, str]

_DETAIL_SIZE = 512


# ---- Errors --------------------------------------------------------------------------------------------
class PolvisError(Exception):
    """An error reported by libpolvis.

    Attributes:
        code: the numeric ``polvis_result`` (e.g. 11).
        name: its symbolic name (e.g. ``"POLVIS_ERR_MISSING_CHANNEL"``).
        message: the library's English sentence for the code.
        detail: the one-line explanation of a layout error naming the channel or layer
            (e.g. ``"S1.G"`` is missing), or ``""``.
    """

    def __init__(self, code: int, detail: str = "", context: str = "") -> None:
        self.code: int = int(code)
        self.name: str = text(lib().polvis_result_name(self.code)) or "POLVIS_ERR_UNKNOWN"
        self.message: str = text(lib().polvis_result_message(self.code)) or ""
        self.detail: str = detail
        self.context: str = context
        parts = [p for p in (context, self.message, detail) if p]
        super().__init__("%s (%s)" % (": ".join(parts), self.name))

    def __reduce__(self) -> Any:  # picklable (e.g. across multiprocessing)
        return (type(self), (self.code, self.detail, self.context))


def _check(code: int, detail: str = "", context: str = "") -> None:
    if code != _lib.OK:
        raise PolvisError(code, detail, context)


# ---- Versions --------------------------------------------------------------------------------------------
def library_version() -> str:
    """Version string of the loaded libpolvis, e.g. ``"0.1.0"``."""
    return text(lib().polvis_version_string()) or ""


def library_path() -> str:
    """Path (or soname) libpolvis was loaded from."""
    return _lib.path()


def _spec_version() -> str:
    return text(lib().polvis_spec_version_string()) or ""


# ---- Argument parsing -------------------------------------------------------------------------------------
def _choice(value: Any, what: str, choices: Sequence[str]) -> int:
    if not isinstance(value, str):
        raise TypeError("polvis: %s must be a str, one of %s; got %r" % (what, ", ".join(choices), value))
    try:
        return choices.index(value)
    except ValueError:
        raise ValueError("polvis: unknown %s %r; expected one of %s"
                         % (what, value, ", ".join(choices))) from None


def _mode(mode: Any) -> int:
    return _choice(mode, "mode", _ALL_MODES) + 1


def _overlay(overlay: Any) -> int:
    return _choice(overlay, "overlay", OVERLAYS)


#: The explicit exposures polvis-c accepts (spec R8: finite and > 0): `--exposure` is read with strtod,
#: which reports ERANGE for a result that overflows or underflows into the subnormals, and polvis-c
#: refuses the exact subnormals strtod gives without it too (hexadecimal ones such as 0x1p-1074), so the
#: CLI takes exactly the normal binary64 numbers DBL_MIN <= k <= DBL_MAX. The binding uses the same range.
EXPOSURE_MIN = sys.float_info.min   # 2.2250738585072014e-308
EXPOSURE_MAX = sys.float_info.max   # 1.7976931348623157e+308


def _real(value: Any, what: str) -> float:
    """A Python or numpy real number as a float. TypeError for anything else (bool included);
    ValueError for an int too large for binary64 (float() would raise OverflowError)."""
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError("polvis: %s must be a number; got %r" % (what, value))
    try:
        return float(value)
    except OverflowError:
        raise ValueError("polvis: %s is out of the binary64 range (|x| <= %r); got an integer of %d "
                         "bits" % (what, EXPOSURE_MAX, int(value).bit_length())) from None


def _reals(values: Any, what: str) -> np.ndarray:
    """A sequence of real numbers as a float64 array (TypeError, or ValueError when out of range)."""
    try:
        return np.asarray(values, dtype=np.float64)
    except OverflowError:
        raise ValueError("polvis: %s: a number is out of the binary64 range" % what) from None
    except TypeError:
        raise TypeError("polvis: %s must be numbers; got %r" % (what, values)) from None
    except ValueError:
        raise ValueError("polvis: %s must be numbers; got %r" % (what, values)) from None


def _utf8(value: str, what: str) -> bytes:
    """UTF-8 bytes of a str; ValueError (not UnicodeEncodeError) naming the argument when it holds
    a lone surrogate, which has no UTF-8 form."""
    try:
        return value.encode("utf-8")
    except UnicodeEncodeError as e:
        raise ValueError("polvis: %s %r is not valid Unicode text (lone surrogate %r at %d)"
                         % (what, value, value[e.start], e.start)) from None


def _exposure(exposure: Any) -> Optional[float]:
    """None for 'auto', else the checked explicit k: a number in [EXPOSURE_MIN, EXPOSURE_MAX], the
    range polvis-c's --exposure accepts."""
    if isinstance(exposure, str):
        if exposure == "auto":
            return None
        raise ValueError("polvis: exposure must be a positive finite number or 'auto'; got %r" % exposure)
    if isinstance(exposure, bool) or not isinstance(exposure, (int, float, np.integer, np.floating)):
        raise TypeError("polvis: exposure must be a positive finite number or 'auto'; got %r"
                        % (exposure,))
    k = _real(exposure, "exposure")
    if not (math.isfinite(k) and k > 0.0):
        raise ValueError("polvis: exposure must be finite and > 0 (spec R8); got %r" % (exposure,))
    if k < EXPOSURE_MIN:
        raise ValueError("polvis: exposure %r is subnormal: polvis-c refuses it, and so does the binding "
                         "(the smallest exposure is %r)" % (exposure, EXPOSURE_MIN))
    return k


_NUMBER = r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_BAND_RE = re.compile(r"^band:\s*(%s)\s*-\s*(%s)\s*(?:nm)?$" % (_NUMBER, _NUMBER))
_PLAIN_DECIMAL = re.compile(r"^[0-9]+(\.[0-9]*)?$")


def _channel_text(name: Any) -> str:
    if isinstance(name, str):
        if name == "":
            raise ValueError("polvis: the channel of a 'channel' reduction must not be empty")
        if "\0" in name:
            raise ValueError("polvis: the channel of a 'channel' reduction must not contain NUL characters")
        return name
    if isinstance(name, (int, float, np.integer, np.floating)) and not isinstance(name, bool):
        x = _real(name, "the channel wavelength")
        if not (math.isfinite(x) and x > 0):
            raise ValueError("polvis: a channel wavelength must be finite and > 0 nm; got %r" % (name,))
        r = repr(x)
        return r if _PLAIN_DECIMAL.match(r) else "%.6f" % x
    raise TypeError("polvis: the channel of a 'channel' reduction must be a str (a suffix such as 'R' or "
                    "'550,000000nm', or a wavelength in nm such as '550'); got %r" % (name,))


def _reduction(reduction: Reduction) -> Tuple[int, Optional[str], float, float]:
    """(kind, channel text, band a, band b) from the Python forms of a reduction."""
    bad = ("polvis: reduction must be 'mean', ('channel', NAME), ('band', A, B), 'channel:NAME' or "
           "'band:A-B'; got %r" % (reduction,))
    if reduction is None or reduction == "mean":
        return _lib.REDUCE_MEAN, None, 0.0, 0.0
    if isinstance(reduction, str):
        if reduction.startswith("channel:"):
            return _lib.REDUCE_CHANNEL, _channel_text(reduction[len("channel:"):]), 0.0, 0.0
        m = _BAND_RE.match(reduction)
        if m:
            return _lib.REDUCE_BAND, None, float(m.group(1)), float(m.group(2))
        raise ValueError(bad)
    if isinstance(reduction, tuple) and reduction:
        if reduction[0] == "mean" and len(reduction) == 1:
            return _lib.REDUCE_MEAN, None, 0.0, 0.0
        if reduction[0] == "channel" and len(reduction) == 2:
            return _lib.REDUCE_CHANNEL, _channel_text(reduction[1]), 0.0, 0.0
        if reduction[0] == "band" and len(reduction) == 3:
            try:
                a, b = float(reduction[1]), float(reduction[2])
            except OverflowError:
                raise ValueError("polvis: band limits are out of the binary64 range; got %r" % (reduction,)) from None
            except (TypeError, ValueError):
                raise TypeError("polvis: band limits must be numbers (nm); got %r" % (reduction,)) from None
            return _lib.REDUCE_BAND, None, a, b
        raise ValueError(bad)
    raise TypeError(bad)


def _opt_str(value: Any, what: str) -> Optional[bytes]:
    if value is None:
        return None
    if not isinstance(value, str):
        raise TypeError("polvis: %s must be a str or None; got %r" % (what, value))
    if "\0" in value:
        raise ValueError("polvis: %s must not contain NUL characters" % what)
    return _utf8(value, what)


def _chromaticities(chroma: Any) -> Optional[Any]:
    if chroma is None:
        return None
    try:
        values = [float(v) for v in np.asarray(chroma, dtype=np.float64).ravel()]
    except OverflowError:
        raise ValueError("polvis: chromaticities: a number is out of the binary64 range") from None
    except (TypeError, ValueError):
        raise TypeError("polvis: chromaticities must be 8 numbers rx ry gx gy bx by wx wy") from None
    if len(values) != 8:
        raise ValueError("polvis: chromaticities must be 8 numbers rx ry gx gy bx by wx wy; got %d"
                         % len(values))
    return (c_float * 8)(*values)


# ---- Layouts -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Layout:
    """The channel layout libpolvis derived from a list of channel names (spec R1-R7).

    Attributes:
        kind: ``"mono"``, ``"rgb"``, ``"xyz"``, ``"spectral"`` or ``"generic"``.
        layer: the selected layer ("" = root layer).
        channels: channel suffixes in spec order (``("R", "G", "B")``, ``("550,000000nm", ...)``,
            ``("S0",)`` for mono).
        wavelengths: wavelengths in nm per channel (spectral layouts), else ``None``.
        components: the Stokes components present, e.g. ``(0, 1, 2, 3)`` or ``(0,)``.
        warnings: warning names, e.g. ``("s0-only",)``.
        handedness: +1 (right / absent) or -1 (left), the sign applied to S3.
        reduction: the recorded reduction text (spec R5), e.g. ``"mean"``, ``"channel:R"``.
        reduction_weights: normalised reduction weight per channel (sum 1).
        grey_weights: normalised grey-luminance weight per channel (sum 1, spec R7).
        input_indices: ``input_indices[k][i]`` is the index into the given names of component Sk of
            channel i, or -1 when that component is absent (read as 0).
    """
    kind: str
    layer: str
    channels: Tuple[str, ...]
    wavelengths: Optional[Tuple[float, ...]]
    components: Tuple[int, ...]
    warnings: Tuple[str, ...]
    handedness: int
    reduction: str
    reduction_weights: Tuple[float, ...]
    grey_weights: Tuple[float, ...]
    input_indices: Tuple[Tuple[int, ...], ...]


class _CLayout:
    """Owns one polvis_layout *."""

    def __init__(self, names: Sequence[str], layer: Any = None, reduction: Reduction = "mean",
                 handedness: Any = None, chromaticities: Any = None) -> None:
        self.ptr = _lib.LayoutPtr()
        if isinstance(names, (str, bytes)):
            raise TypeError("polvis: channel names must be a sequence of str, not a single string")
        names = list(names)
        for n in names:
            if not isinstance(n, str):
                raise TypeError("polvis: channel names must be str; got %r" % (n,))
            if "\0" in n:
                raise ValueError("polvis: channel name %r contains a NUL character" % n)
        if not names:
            raise ValueError("polvis: no channels given")
        if len(names) > _lib.MAX_NAMES:
            raise ValueError("polvis: at most %d channels are supported; got %d" % (_lib.MAX_NAMES, len(names)))
        kind, channel, a, b = _reduction(reduction)
        params = _lib.LayoutParams()
        lib().polvis_layout_params_init(byref(params))
        params.reduction = kind
        params.layer = _opt_str(layer, "layer")
        params.channel = _utf8(channel, "channel") if channel is not None else None
        params.band_min_nm = a
        params.band_max_nm = b
        params.handedness = _opt_str(handedness, "handedness")
        self._chroma = _chromaticities(chromaticities)
        if self._chroma is not None:
            params.chromaticities = ctypes.cast(self._chroma, POINTER(c_float))
        encoded = (c_char_p * len(names))(*[_utf8(n, "channel name") for n in names])
        detail = ctypes.create_string_buffer(_DETAIL_SIZE)
        rc = lib().polvis_layout_create(byref(params), encoded, len(names), byref(self.ptr),
                                        detail, _DETAIL_SIZE)
        _check(rc, text(detail.value) or "")
        self.names = names

    def close(self) -> None:
        if self.ptr:
            lib().polvis_layout_destroy(self.ptr)
            self.ptr = _lib.LayoutPtr()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown
            pass

    def info(self) -> Layout:
        L, p = lib(), self.ptr
        n = L.polvis_layout_channel_count(p)
        kind = text(L.polvis_layout_kind_name(L.polvis_layout_kind(p))) or ""
        comps = L.polvis_layout_components(p)
        warn = L.polvis_layout_warnings(p)
        return Layout(
            kind=kind,
            layer=text(L.polvis_layout_layer(p)) or "",
            channels=tuple(text(L.polvis_layout_channel_suffix(p, i)) or "" for i in range(n)),
            wavelengths=(tuple(L.polvis_layout_channel_wavelength(p, i) for i in range(n))
                         if kind == "spectral" else None),
            components=tuple(k for k in range(4) if comps & (1 << k)),
            warnings=("s0-only",) if warn & _lib.WARN_S0_ONLY else (),
            handedness=int(L.polvis_layout_handedness(p)),
            reduction=text(L.polvis_layout_reduction_text(p)) or "",
            reduction_weights=tuple(L.polvis_layout_reduction_weight(p, i) for i in range(n)),
            grey_weights=tuple(L.polvis_layout_grey_weight(p, i) for i in range(n)),
            input_indices=tuple(tuple(int(L.polvis_layout_input_index(p, k, i)) for i in range(n))
                                for k in range(4)),
        )

    def used_indices(self) -> List[int]:
        L, p = lib(), self.ptr
        n = L.polvis_layout_channel_count(p)
        used = {L.polvis_layout_input_index(p, k, i) for k in range(4) for i in range(n)}
        return sorted(i for i in used if i >= 0)


def parse_channels(names: Sequence[str], *, layer: Optional[str] = None, reduction: Reduction = "mean",
                   handedness: Optional[str] = None,
                   chromaticities: Optional[Sequence[float]] = None) -> Layout:
    """Parse channel names (e.g. an EXR part's channel list, any order) into a :class:`Layout`.

    Names that are not Stokes channels (``R``, ``A``, ``depth.Z``...) are ignored (spec R1).
    Raises :class:`PolvisError` for an invalid layout (its ``detail`` names the channel or layer),
    TypeError/ValueError for arguments of the wrong type or value.
    """
    cl = _CLayout(names, layer, reduction, handedness, chromaticities)
    try:
        return cl.info()
    finally:
        cl.close()


@dataclass(frozen=True)
class ChannelName:
    """One Stokes channel name parsed by spec R1/R2 (see :func:`parse_channel_name`)."""
    component: int
    layer: str
    suffix: str
    wavelength_fm: int  # 0 when the suffix is not a wavelength

    @property
    def wavelength_nm(self) -> Optional[float]:
        """The wavelength in nm (lambda_fm / 1e6), or None."""
        return self.wavelength_fm / 1e6 if self.wavelength_fm else None


def parse_channel_name(name: str) -> Optional[ChannelName]:
    """Parse one channel name by spec R1 (no layout validation).

    Returns None for a name that is not a Stokes channel (it would be ignored), raises
    :class:`PolvisError` (``POLVIS_ERR_BAD_CHANNEL_NAME`` / ``POLVIS_ERR_BAD_WAVELENGTH``) for a
    malformed one.
    """
    raw = _opt_str(name, "channel name")
    if raw is None:
        raise TypeError("polvis: channel name must be a str")
    size = len(raw) + 1
    comp = c_uint32()
    layer = ctypes.create_string_buffer(size)
    suffix = ctypes.create_string_buffer(size)
    fm = c_int64()
    rc = lib().polvis_parse_channel_name(raw, byref(comp), layer, size, suffix, size, byref(fm))
    if rc == 10:  # POLVIS_ERR_NO_STOKES: not a Stokes channel
        return None
    _check(rc, name)
    return ChannelName(int(comp.value), text(layer.value) or "", text(suffix.value) or "", int(fm.value))


# ---- Input arrays -> planes --------------------------------------------------------------------------
def _sample(a: np.ndarray, what: str) -> Tuple[np.ndarray, int]:
    """The array to pass (the same one when possible) and its POLVIS_SAMPLE_* type."""
    dt = a.dtype
    if dt.kind == "f" and dt.itemsize in (2, 4, 8):
        t = {2: _lib.SAMPLE_HALF, 4: _lib.SAMPLE_FLOAT, 8: _lib.SAMPLE_DOUBLE}[dt.itemsize]
    elif dt.kind == "u" and dt.itemsize == 4:
        t = _lib.SAMPLE_UINT
    elif dt.kind in "biu":
        return np.asarray(a, dtype=np.float64), _lib.SAMPLE_DOUBLE
    else:
        raise TypeError("polvis: %s has dtype %s; expected float16/32/64 or uint32 (integers and bools "
                        "are converted to float64)" % (what, dt))
    if not dt.isnative:
        a = a.astype(dt.newbyteorder("="))
    return a, t  # libpolvis needs no alignment: misaligned views are read in place too


def _wavelength_suffix(nm: float) -> str:
    """The channel suffix of a wavelength in nm, with a decimal comma (spec R1), e.g. '550,500000nm'.

    Spec 3.8: an array wavelength is lambda_fm = round_half_away(nm * 1e6), the product taken in binary64.
    The suffix writes that integer number of femtometres exactly (nm with six decimals), so the library
    parses it back to the same lambda_fm. (Writing repr(nm) instead would round the decimal, not the
    binary64 product, and differ by 1 fm near half-femtometre ties.)
    """
    x = float(nm) * 1e6
    fm = math.floor(x)
    if x - fm >= 0.5:  # exact for x < 2**52; larger binary64 values are integers already
        fm += 1
    fm = int(fm)
    return "%d,%06dnm" % (fm // 1000000, fm % 1000000)


class _Planes:
    """Channel names plus the numpy arrays (H, W) behind them, in one order."""

    def __init__(self, names: List[str], arrays: List[Optional[np.ndarray]], shape: Optional[Tuple[int, int]],
                 keep: Any = None) -> None:
        self.names = names
        self.arrays = arrays
        self.shape = shape
        self.keep = keep


def _from_array(stokes: np.ndarray, layout: Optional[str], wavelengths: Any,
                channels: Optional[Sequence[str]]) -> Tuple[_Planes, Optional[str]]:
    if stokes.ndim not in (3, 4) or stokes.shape[-1] != 4:
        raise ValueError("polvis: a Stokes array must have shape (H, W, 4) (mono) or (H, W, C, 4) with "
                         "layout=...; got shape %s" % (stokes.shape,))
    if layout is not None:
        _choice(layout, "layout", LAYOUTS)
    if stokes.ndim == 3:
        if layout not in (None, "mono"):
            raise ValueError("polvis: an (H, W, 4) array is a mono layout; use shape (H, W, C, 4) for "
                             "layout=%r" % layout)
        stokes = stokes[:, :, np.newaxis, :]
        layout = "mono"
    if layout is None:
        raise ValueError("polvis: an (H, W, C, 4) array needs layout='rgb', 'xyz', 'generic', 'spectral' "
                         "(or 'mono' for C = 1)")
    c = stokes.shape[2]
    if wavelengths is not None and layout != "spectral":
        raise ValueError("polvis: wavelengths= is only used with layout='spectral'")
    if channels is not None and layout != "generic":
        raise ValueError("polvis: channels= is only used with layout='generic'")
    if layout == "mono":
        if c != 1:
            raise ValueError("polvis: layout='mono' needs C = 1; got shape %s" % (stokes.shape,))
        suffixes: Optional[List[str]] = None
    elif layout in ("rgb", "xyz"):
        if c != 3:
            raise ValueError("polvis: layout=%r needs C = 3 channels; got shape %s" % (layout, stokes.shape))
        suffixes = list("RGB" if layout == "rgb" else "XYZ")
    elif layout == "spectral":
        if wavelengths is None:
            raise ValueError("polvis: layout='spectral' needs wavelengths= (nm, one per channel)")
        wl = _reals(wavelengths, "wavelengths").ravel()
        if wl.size != c:
            raise ValueError("polvis: %d wavelengths given for %d channels" % (wl.size, c))
        if not np.all(np.isfinite(wl)) or not np.all(wl > 0):
            raise ValueError("polvis: wavelengths must be finite and > 0 nm")
        suffixes = [_wavelength_suffix(x) for x in wl]
    else:  # generic
        if channels is None:
            width = len(str(c - 1))
            suffixes = ["C%0*d" % (width, i) for i in range(c)]
        else:
            if isinstance(channels, str) or len(channels) != c:
                raise ValueError("polvis: channels= must list %d suffixes" % c)
            suffixes = [str(s) for s in channels]
            for sfx in suffixes:
                if sfx == "" or "." in sfx or sfx == "A" or "\0" in sfx:
                    raise ValueError("polvis: bad generic channel suffix %r (non-empty, no '.', not 'A')"
                                     % sfx)
    a, t = _sample(stokes, "the Stokes array")
    names: List[str] = []
    arrays: List[Optional[np.ndarray]] = []
    for k in range(4):
        for i in range(c):
            names.append("S%d" % k if suffixes is None else "S%d.%s" % (k, suffixes[i]))
            arrays.append(a[:, :, i, k])
    return _Planes(names, arrays, (a.shape[0], a.shape[1]), keep=a), layout


def _from_mapping(stokes: Mapping[str, Any]) -> _Planes:
    names: List[str] = []
    arrays: List[Optional[np.ndarray]] = []
    for name, value in stokes.items():
        if not isinstance(name, str):
            raise TypeError("polvis: channel names (dict keys) must be str; got %r" % (name,))
        names.append(name)
        arrays.append(value)
    return _Planes(names, arrays, None)


# ---- Mitsuba 3 objects (recognised by their type, without importing mitsuba or drjit) ---------------
_STOKES_HINT = ("Mitsuba writes S0..S3 only with the 'stokes' integrator in a polarised variant, e.g. "
                "mi.set_variant('scalar_spectral_polarized') and 'integrator': {'type': 'stokes', "
                "'nested': {'type': 'path'}}")
_TENSOR_NAMES_HINT = ("for the mi.render() result of an hdrfilm pass channel_names=['R', 'G', 'B'] + "
                      "scene.integrator().aov_names() (pixel_format 'rgb'; 'rgba' adds 'A' after 'B'), "
                      "or pass the film's mi.Bitmap (scene.sensors()[0].film().bitmap()) instead")


def _module_root(obj: Any) -> str:
    return (getattr(type(obj), "__module__", "") or "").split(".")[0]


def _is_bitmap(obj: Any) -> bool:
    return _module_root(obj) == "mitsuba" and type(obj).__name__ == "Bitmap"


def _is_drjit(obj: Any) -> bool:
    return _module_root(obj) == "drjit"


def _has_stokes(names: Sequence[str]) -> bool:
    for n in names:
        try:
            if parse_channel_name(n) is not None:
                return True
        except PolvisError:
            return True  # a malformed Stokes name: the layout reports it
    return False


def _short_list(names: Sequence[str], limit: int = 8) -> str:
    shown = ", ".join(names[:limit])
    return shown + (", ... (%d in all)" % len(names) if len(names) > limit else "")


def _bitmap_planes(bmp: Any, prefix: str = "") -> Tuple[List[str], List[np.ndarray], np.ndarray]:
    """Channel names (with `prefix`) and (H, W) views of one mi.Bitmap (no copy)."""
    if bmp.srgb_gamma():
        raise ValueError("polvis: this mi.Bitmap is sRGB-encoded (srgb_gamma() is True), not linear "
                         "Stokes data; pass the film's float Bitmap (film.bitmap()) or one read from EXR")
    st = bmp.struct_()
    names = [prefix + str(st[i].name) for i in range(bmp.channel_count())]
    a = np.asarray(bmp)
    if a.ndim == 2:
        a = a[:, :, np.newaxis]
    if a.ndim != 3 or a.shape[2] != len(names):
        raise ValueError("polvis: cannot read this mi.Bitmap as (H, W, %d) pixels; got shape %s"
                         % (len(names), a.shape))
    return names, [a[:, :, i] for i in range(len(names))], a


def _from_bitmap(bmp: Any) -> _Planes:
    names, arrays, a = _bitmap_planes(bmp)
    if not _has_stokes(names):
        raise ValueError("polvis: the mi.Bitmap has no Stokes channels (S0..S3); its channels are %s. %s"
                         % (_short_list(names), _STOKES_HINT))
    return _Planes(names, list(arrays), (a.shape[0], a.shape[1]), keep=a)


def _from_bitmap_layers(layers: Sequence[Tuple[Any, Any]]) -> _Planes:
    """dict(bitmap.split()): layer name ('<root>' for the root layer) -> mi.Bitmap of its channels."""
    names: List[str] = []
    arrays: List[Optional[np.ndarray]] = []
    keep = []
    for layer, bmp in layers:
        if not isinstance(layer, str):
            raise TypeError("polvis: layer names (dict keys) must be str; got %r" % (layer,))
        if not _is_bitmap(bmp):
            raise TypeError("polvis: a dict of mi.Bitmap layers (dict(bitmap.split())) must hold only "
                            "mi.Bitmap values; %r is a %s" % (layer, type(bmp).__name__))
        prefix = "" if layer in ("<root>", "") else layer + "."
        n, a, whole = _bitmap_planes(bmp, prefix)
        names += n
        arrays += a
        keep.append(whole)
    seen = set()
    for n in names:
        if n in seen:
            raise ValueError("polvis: channel %r occurs twice in the mi.Bitmap layers" % n)
        seen.add(n)
    if not names:
        raise ValueError("polvis: no channels given")
    if not _has_stokes(names):
        raise ValueError("polvis: the mi.Bitmap layers (%s) hold no Stokes channels (S0..S3). %s"
                         % (_short_list([str(k) for k, _ in layers]), _STOKES_HINT))
    return _Planes(names, arrays, None, keep=keep)


def _from_named_array(stokes: Any, channel_names: Any) -> _Planes:
    """An (H, W, N) array or Dr.Jit tensor whose channel i is called channel_names[i]."""
    if isinstance(channel_names, (str, bytes)) or not isinstance(channel_names, Sequence):
        raise TypeError("polvis: channel_names must be a sequence of str (one per channel of the last "
                        "axis); got %r" % (channel_names,))
    names = list(channel_names)
    for n in names:
        if not isinstance(n, str):
            raise TypeError("polvis: channel_names must be str; got %r" % (n,))
    a = np.asarray(stokes)
    if a.ndim != 3:
        raise ValueError("polvis: channel_names= names the last axis of an (H, W, N) array; got shape %s"
                         % (a.shape,))
    if len(names) != a.shape[2]:
        raise ValueError("polvis: %d channel_names for %d channels (shape %s); give one name per channel, "
                         "in order: %s" % (len(names), a.shape[2], a.shape, _TENSOR_NAMES_HINT))
    if len(set(names)) != len(names):
        dup = sorted({n for n in names if names.count(n) > 1})
        raise ValueError("polvis: channel_names has duplicates: %s" % ", ".join(dup))
    if not _has_stokes(names):
        raise ValueError("polvis: none of the channel_names is a Stokes channel (S0..S3): %s. %s"
                         % (_short_list(names), _STOKES_HINT))
    return _Planes(names, [a[:, :, i] for i in range(len(names))], (a.shape[0], a.shape[1]), keep=a)


def _is_layer_list(stokes: Any) -> bool:
    """bitmap.split() itself: a list of (layer name, mi.Bitmap) pairs."""
    return (isinstance(stokes, (list, tuple)) and len(stokes) > 0
            and all(isinstance(t, tuple) and len(t) == 2 and _is_bitmap(t[1]) for t in stokes))


def _prepare(stokes: StokesInput, layout: Optional[str], wavelengths: Any,
             channels: Optional[Sequence[str]], channel_names: Any = None) -> Tuple[_Planes, Optional[str]]:
    if channel_names is not None:
        if isinstance(stokes, Mapping) or _is_bitmap(stokes) or _is_layer_list(stokes):
            raise ValueError("polvis: channel_names= is for an (H, W, N) array or tensor; a dict or a "
                             "mi.Bitmap carries its own channel names")
        if layout is not None or wavelengths is not None or channels is not None:
            raise ValueError("polvis: give either channel_names= (named channels) or layout= / "
                             "wavelengths= / channels= (a Stokes array), not both")
        return _from_named_array(stokes, channel_names), None
    mitsuba = _is_bitmap(stokes) or _is_layer_list(stokes) or (
        isinstance(stokes, Mapping) and any(_is_bitmap(v) for v in stokes.values()))
    if mitsuba and (layout is not None or wavelengths is not None or channels is not None):
        raise ValueError("polvis: layout=, wavelengths= and channels= are for arrays; a mi.Bitmap is "
                         "described by its channel names")
    if _is_bitmap(stokes):
        return _from_bitmap(stokes), None
    if _is_layer_list(stokes):
        return _from_bitmap_layers(list(stokes)), None
    if isinstance(stokes, Mapping):
        if layout is not None or wavelengths is not None or channels is not None:
            raise ValueError("polvis: layout=, wavelengths= and channels= are for arrays; a dict of "
                             "channels is described by its names")
        if mitsuba:
            return _from_bitmap_layers(list(stokes.items())), None
        return _from_mapping(stokes), None
    if _is_drjit(stokes) and layout is None:
        shape = tuple(getattr(stokes, "shape", ()) or ())
        raise ValueError("polvis: a Dr.Jit tensor of shape %s (e.g. the mi.render() result) carries no "
                         "channel names, and polvis does not guess them: %s. (A Stokes array with an "
                         "explicit layout= is also accepted.)" % (shape, _TENSOR_NAMES_HINT))
    if isinstance(stokes, (list, tuple)) or hasattr(stokes, "__array__") or _is_drjit(stokes):
        stokes = np.asarray(stokes)
    if not isinstance(stokes, np.ndarray):
        raise TypeError("polvis: stokes must be a numpy array (H, W, 4) / (H, W, C, 4), an (H, W, N) "
                        "array with channel_names=, a dict of channel name -> (H, W) array, a mi.Bitmap "
                        "or dict(bitmap.split()); got %s" % type(stokes).__name__)
    if stokes.ndim == 3 and stokes.shape[-1] != 4 and layout is None:
        raise ValueError("polvis: a Stokes array must have shape (H, W, 4) (mono) or (H, W, C, 4) with "
                         "layout=...; got shape %s. If the last axis holds %d named channels (e.g. "
                         "np.asarray(bitmap) or the mi.render() result), pass channel_names=: %s"
                         % (stokes.shape, stokes.shape[-1], _TENSOR_NAMES_HINT))
    return _from_array(stokes, layout, wavelengths, channels)


class _Bound:
    """A layout together with its C plane array for one image."""

    def __init__(self, stokes: StokesInput, layout: Optional[str], wavelengths: Any,
                 channels: Optional[Sequence[str]], layer: Optional[str], reduction: Reduction,
                 handedness: Optional[str], chromaticities: Any, channel_names: Any = None) -> None:
        planes, kind = _prepare(stokes, layout, wavelengths, channels, channel_names)
        self.layout = _CLayout(planes.names, layer, reduction, handedness, chromaticities)
        info_kind = text(lib().polvis_layout_kind_name(lib().polvis_layout_kind(self.layout.ptr)))
        if kind is not None and info_kind != kind:
            raise ValueError("polvis: the channels given make a %r layout, not %r" % (info_kind, kind))
        used = self.layout.used_indices()
        shape = planes.shape
        keep: List[Any] = [planes.keep]
        self.count = len(planes.names)
        self.planes = (_lib.Plane * self.count)()
        for idx in used:
            a = planes.arrays[idx]
            name = planes.names[idx]
            if not isinstance(a, np.ndarray):
                if a is None:
                    raise TypeError("polvis: channel %r is None" % name)
                a = np.asarray(a)
            if a.ndim != 2:
                raise ValueError("polvis: channel %r must be a 2-D (H, W) array; got shape %s"
                                 % (name, a.shape))
            if shape is None:
                shape = (a.shape[0], a.shape[1])
            elif a.shape != shape:
                raise ValueError("polvis: channel %r has shape %s, others %s" % (name, a.shape, shape))
            a, t = _sample(a, "channel %r" % name)
            keep.append(a)
            p = self.planes[idx]
            p.data = a.ctypes.data if a.size else None
            p.x_stride = a.strides[1]
            p.y_stride = a.strides[0]
            p.type = t
            p.reserved = 0
        assert shape is not None
        if shape[0] >= 2 ** 32 or shape[1] >= 2 ** 32:
            raise ValueError("polvis: image too large: %s" % (shape,))
        self.keep = keep
        self.height, self.width = int(shape[0]), int(shape[1])

    def band(self, y0: int) -> Any:
        """A plane array for the rows starting at y0 (the same arrays, offset pointers)."""
        if y0 == 0:
            return self.planes
        out = (_lib.Plane * self.count)()
        for i in range(self.count):
            src = self.planes[i]
            if src.data:
                out[i].data = src.data + y0 * src.y_stride
                out[i].x_stride = src.x_stride
                out[i].y_stride = src.y_stride
                out[i].type = src.type
        return out

    def close(self) -> None:
        self.layout.close()


def _bands(rows: int, threads: int) -> Iterator[Tuple[int, int]]:
    n = max(1, min(threads, rows))
    step = -(-rows // n)
    for y0 in range(0, rows, step):
        yield y0, min(rows, y0 + step)


def _threads(threads: Any) -> int:
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError("polvis: threads must be an int >= 1; got %r" % (threads,))
    return int(threads)


def _auto_exposure(b: _Bound) -> float:
    s = _lib.ExposureSum()
    k = c_double()
    if b.width and b.height:
        _check(lib().polvis_exposure_add(byref(s), b.layout.ptr, b.planes, b.count, b.width, b.height))
    _check(lib().polvis_exposure_finish(byref(s), byref(k)))
    return float(k.value)


# ---- Rendering -----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Rendering:
    """Result of :func:`render`: the image and what was recorded about it (spec R13 metadata)."""
    image: np.ndarray          #: uint8 (H, W, 3), sRGB-encoded R, G, B
    mode: str
    overlay: str
    exposure: float            #: the k that was used
    exposure_rule: str         #: "explicit" or "auto"
    reduction: str             #: the recorded reduction text, e.g. "mean", "band:500-600nm"
    layout: Layout
    sanity: Dict[str, int]     #: pixels per sanity cause (spec R12), keys SANITY_CAUSES
    raw: bool = False          #: modes s1..s3: the raw component k*Sj (spec 17.1), else Sj/S0

    def text_chunks(self, software: str) -> List[Tuple[str, str]]:
        """The PNG tEXt entries of spec R13, in order, with ``Software`` = software (made by
        :func:`polvis.png.plot_text`, the one place that knows the keys); for s1..s3 (spec 1.1, 17.4) the key
        ``polvis:component`` comes before ``Software``."""
        chunks = _png.plot_text(_spec_version(), self.mode, self.overlay, self.exposure, self.exposure_rule,
                                self.reduction, self.layout.kind, software)
        if self.mode in COMPONENT_MODES:
            chunks.insert(len(chunks) - 1, ("polvis:component", "raw" if self.raw else "normalised"))
        return chunks

    def _repr_png_(self) -> bytes:
        """PNG bytes of the image (with the spec R13 chunks), for Jupyter's rich display."""
        return _png.encode(self.image, self.text_chunks("polvis-python %s" % library_version()))

    @property
    def caption(self) -> str:
        """What the plot shows, with the composition (overlay type) always stated ([WW10] §4.3), e.g.
        ``"DOP, direct overlay, k = 1"`` or ``"plane, stand-alone, k = 0.5016 (auto)"``."""
        k = "%.4g" % self.exposure + (" (auto)" if self.exposure_rule == "auto" else "")
        return "%s, %s, k = %s" % (_MODE_TITLES[self.mode], _OVERLAY_TITLES[self.overlay], k)


def render(stokes: StokesInput, mode: str = "dop", overlay: str = "none", exposure: Exposure = 1.0,
           reduction: Reduction = "mean", layout: Optional[str] = None,
           wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
           layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
           chromaticities: Optional[Sequence[float]] = None, threads: int = 1,
           channel_names: Optional[Sequence[str]] = None, raw: bool = False) -> Rendering:
    """Like :func:`visualise`, but returns a :class:`Rendering` with the metadata and sanity counts.

    ``raw=True`` (modes 's1', 's2', 's3' only): plot k*Sj instead of Sj/S0 (spec 1.1, 17.1)."""
    if not isinstance(raw, bool):
        raise TypeError("polvis: raw must be a bool; got %r" % (raw,))
    m = _mode(mode)
    o = _overlay(overlay)
    k = _exposure(exposure)
    nthreads = _threads(threads)
    b = _Bound(stokes, layout, wavelengths, channels, layer, reduction, handedness, chromaticities,
               channel_names)
    try:
        rule = "explicit" if k is not None else "auto"
        if k is None:
            k = _auto_exposure(b)
        params = _lib.RenderParams()
        lib().polvis_render_params_init(byref(params))
        params.mode, params.overlay, params.exposure = m, o, k
        params.flags = _lib.RENDER_RAW if raw else 0
        _check(lib().polvis_render_params_check(byref(params)), "", "render parameters")
        out = np.empty((b.height, b.width, 3), dtype=np.uint8)
        counts = _lib.SanityCounts()
        if b.width and b.height:
            stride = 3 * b.width
            base = out.ctypes.data

            def run(y0: int, y1: int) -> Tuple[int, Any]:
                c = _lib.SanityCounts()
                rc = lib().polvis_render(b.layout.ptr, byref(params), b.band(y0), b.count, b.width,
                                         y1 - y0, ctypes.cast(base + y0 * stride, POINTER(c_uint8)),
                                         stride, byref(c))
                return rc, c

            bands = list(_bands(b.height, nthreads))
            if len(bands) == 1:
                results = [run(*bands[0])]
            else:
                with ThreadPoolExecutor(len(bands)) as ex:
                    results = list(ex.map(lambda yy: run(*yy), bands))
            for rc, c in results:
                _check(rc)
                for i in range(_lib.SANITY_CAUSE_COUNT):
                    counts.count[i] += c.count[i]
        info = b.layout.info()
        return Rendering(image=out, mode=_ALL_MODES[m - 1], overlay=OVERLAYS[o], exposure=k, exposure_rule=rule,
                         reduction=info.reduction, layout=info,
                         sanity={SANITY_CAUSES[i]: int(counts.count[i])
                                 for i in range(_lib.SANITY_CAUSE_COUNT)}, raw=raw and m >= _lib.MODE_S1)
    finally:
        b.close()


def visualise(stokes: StokesInput, mode: str = "dop", overlay: str = "none", exposure: Exposure = 1.0,
              reduction: Reduction = "mean", layout: Optional[str] = None,
              wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
              layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
              chromaticities: Optional[Sequence[float]] = None, threads: int = 1,
              channel_names: Optional[Sequence[str]] = None, raw: bool = False) -> np.ndarray:
    """Render one polarisation plot (spec R10-R13) as a uint8 (H, W, 3) sRGB array.

    Args:
        stokes: the Stokes image, one of
            - a numpy array (H, W, 4): one (mono) Stokes vector S0..S3 per pixel;
            - a numpy array (H, W, C, 4) with ``layout=`` 'rgb' / 'xyz' (C = 3), 'spectral'
              (with ``wavelengths=``), 'generic' (optional ``channels=`` suffixes) or 'mono' (C = 1);
            - a dict channel name -> (H, W) array, names as in an EXR file (spec R1), e.g.
              ``{"S0.R": ..., "S1.R": ..., ...}``; non-Stokes channels are ignored;
            - an (H, W, N) array or Dr.Jit tensor (the ``mi.render()`` result) with
              ``channel_names=`` (one name per channel of the last axis);
            - a Mitsuba 3 ``mi.Bitmap`` (its channel names are used), or ``dict(bitmap.split())``
              (layer name -> ``mi.Bitmap``; ``'<root>'`` is the root layer).
            An (H, W, N) array with N != 4 or any Dr.Jit tensor without ``channel_names=`` (or
            ``layout=``) raises ValueError: polvis never guesses channels.
            Arrays may be float16, float32, float64 or uint32 in any memory layout: they are passed
            to C without copying (numpy strides become plane strides). Only non-native byte order
            and integer/bool dtypes are converted (to native / float64).
        mode: 'dop', 'top', 'plane', 'chirality' or 'sanity'; or (spec 1.1, section 17) the Stokes
            component plots 's1', 's2', 's3' (normalised by S0; ``raw=True``: k*Sj).
        overlay: 'none', 'direct' or 'luminance'.
        exposure: k > 0 (finite), or 'auto' (k = 0.18 / geometric mean of the grey luminance).
        reduction: 'mean', ('channel', NAME) / 'channel:NAME', ('band', A, B) / 'band:A-B' (nm).
        layout: the meaning of the C axis of an (H, W, C, 4) array (see above).
        wavelengths: nm per channel for layout='spectral'; channels are named like ``S0.550,5nm``.
        handedness: the polarisationHandedness attribute: None / 'right' (S3 as is) or 'left'.
        layer: the layer to use when a dict holds several (``""`` = root layer).
        channels: generic suffixes for layout='generic' (default ``C0, C1, ...``).
        chromaticities: 8 numbers (EXR chromaticities) for the grey weights of an RGB layout.
        threads: render in this many row bands on threads (the GIL is released during C calls).
        channel_names: names of the N channels of an (H, W, N) array or tensor, e.g.
            ``["R", "G", "B"] + scene.integrator().aov_names()`` for ``mi.render()`` of an 'rgb' hdrfilm.

    Returns:
        numpy uint8 array (H, W, 3).

    Raises:
        TypeError, ValueError: wrong argument type, shape, dtype or value.
        PolvisError: the library refused the layout or parameters (``.code``, ``.name``,
            ``.detail``).

    The GIL is released while libpolvis runs (ctypes.CDLL), so other Python threads keep running.
    """
    return render(stokes, mode, overlay, exposure, reduction, layout, wavelengths, handedness, layer=layer,
                  channels=channels, chromaticities=chromaticities, threads=threads,
                  channel_names=channel_names, raw=raw).image


def sanity(stokes: StokesInput, reduction: Reduction = "mean", layout: Optional[str] = None,
           wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
           layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
           chromaticities: Optional[Sequence[float]] = None, threads: int = 1,
           channel_names: Optional[Sequence[str]] = None) -> Dict[str, int]:
    """Count pixels per sanity cause (spec R12) over all channels of the layer.

    Returns a dict with the keys of :data:`SANITY_CAUSES` ('clean', 'dop', 's0-zero',
    's0-negative', 'nonfinite'); the counts partition the image. Arguments as for :func:`visualise`.
    """
    return render(stokes, "sanity", "none", 1.0, reduction, layout, wavelengths, handedness, layer=layer,
                  channels=channels, chromaticities=chromaticities, threads=threads,
                  channel_names=channel_names).sanity


def auto_exposure(stokes: StokesInput, reduction: Reduction = "mean", layout: Optional[str] = None,
                  wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
                  layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
                  chromaticities: Optional[Sequence[float]] = None,
                  channel_names: Optional[Sequence[str]] = None) -> float:
    """The automatic exposure k of spec R8 for an image (the k that exposure='auto' uses)."""
    b = _Bound(stokes, layout, wavelengths, channels, layer, reduction, handedness, chromaticities,
               channel_names)
    try:
        return _auto_exposure(b)
    finally:
        b.close()


_ROWS_PER_BAND = 64


def _reduce(stokes: StokesInput, want_reduced: bool, reduction: Reduction, layout: Optional[str],
            wavelengths: Any, handedness: Optional[str], layer: Optional[str],
            channels: Optional[Sequence[str]], chromaticities: Any,
            channel_names: Any = None) -> Tuple[np.ndarray, np.ndarray]:
    b = _Bound(stokes, layout, wavelengths, channels, layer, reduction, handedness, chromaticities,
               channel_names)
    try:
        h, w = b.height, b.width
        causes_out = np.empty((h, w), dtype=np.uint8)
        if want_reduced:
            reduced = np.empty((h, w, _lib.REDUCED_STRIDE), dtype=np.float64)
        else:
            reduced = np.empty((min(h, _ROWS_PER_BAND), w, _lib.REDUCED_STRIDE), dtype=np.float64)
        if w and h:
            for y0 in range(0, h, _ROWS_PER_BAND):
                y1 = min(h, y0 + _ROWS_PER_BAND)
                dst = reduced[y0:y1] if want_reduced else reduced
                rc = lib().polvis_reduce(b.layout.ptr, b.band(y0), b.count, w, y1 - y0,
                                         dst.ctypes.data_as(POINTER(c_double)),
                                         causes_out[y0:y1].ctypes.data_as(POINTER(c_uint8)))
                _check(rc)
        return reduced, causes_out
    finally:
        b.close()


def reduce(stokes: StokesInput, reduction: Reduction = "mean", layout: Optional[str] = None,
           wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
           layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
           chromaticities: Optional[Sequence[float]] = None,
           channel_names: Optional[Sequence[str]] = None) -> np.ndarray:
    """Reduce an image to one Stokes vector per pixel (spec R5, R7).

    Returns float64 (H, W, 5): S0, S1, S2, S3 after reduction and the grey luminance Y (before
    exposure). Feed it to :func:`shade`. Arguments as for :func:`visualise`.
    """
    return _reduce(stokes, True, reduction, layout, wavelengths, handedness, layer, channels,
                   chromaticities, channel_names)[0]


def causes(stokes: StokesInput, layout: Optional[str] = None,
           wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
           layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
           channel_names: Optional[Sequence[str]] = None) -> np.ndarray:
    """Per-pixel sanity cause (spec R12) as uint8 (H, W): indices into :data:`SANITY_CAUSES`."""
    return _reduce(stokes, False, "mean", layout, wavelengths, handedness, layer, channels, None,
                   channel_names)[1]


def shade(reduced: np.ndarray, causes: Optional[np.ndarray] = None, mode: str = "dop",
          overlay: str = "none", exposure: Exposure = 1.0) -> np.ndarray:
    """Shade reduced records (H, W, 5) = S0, S1, S2, S3, Y into uint8 (H, W, 3) (spec R9-R13).

    ``causes`` (uint8 (H, W), values 0..4) is required for mode 'sanity'. The records are copied
    only if they are not C-contiguous float64.
    """
    m = _mode(mode)
    o = _overlay(overlay)
    k = _exposure(exposure)
    if not isinstance(reduced, np.ndarray):
        reduced = np.asarray(reduced)
    if reduced.ndim != 3 or reduced.shape[2] != _lib.REDUCED_STRIDE:
        raise ValueError("polvis: reduced records must have shape (H, W, 5); got %s" % (reduced.shape,))
    if reduced.dtype.kind not in "fiub":
        raise TypeError("polvis: reduced records must be real numbers; got dtype %s" % reduced.dtype)
    red = np.ascontiguousarray(reduced, dtype=np.float64)
    h, w = red.shape[0], red.shape[1]
    cz = None
    if causes is not None:
        causes = np.asarray(causes)
        if causes.shape != (h, w):
            raise ValueError("polvis: causes must have shape %s; got %s" % ((h, w), causes.shape))
        if causes.dtype.kind not in "iu":
            raise TypeError("polvis: causes must be integers 0..4; got dtype %s" % causes.dtype)
        if causes.size and (causes.min() < 0 or causes.max() >= _lib.SANITY_CAUSE_COUNT):
            raise ValueError("polvis: causes must lie in 0..4")
        cz = np.ascontiguousarray(causes, dtype=np.uint8)
    elif m == _lib.MODE_SANITY:
        raise ValueError("polvis: mode 'sanity' needs causes= (from polvis.causes())")
    if k is None:
        s = _lib.ExposureSum()
        kk = c_double()
        if red.size:
            _check(lib().polvis_exposure_add_reduced(byref(s), red.ctypes.data_as(POINTER(c_double)), h * w))
        _check(lib().polvis_exposure_finish(byref(s), byref(kk)))
        k = kk.value
    params = _lib.RenderParams()
    lib().polvis_render_params_init(byref(params))
    params.mode, params.overlay, params.exposure = m, o, k
    out = np.empty((h, w, 3), dtype=np.uint8)
    if h and w:
        rc = lib().polvis_shade(byref(params), red.ctypes.data_as(POINTER(c_double)),
                                cz.ctypes.data_as(POINTER(c_uint8)) if cz is not None else None,
                                w, h, out.ctypes.data_as(POINTER(c_uint8)), 3 * w, None)
        _check(rc)
    return out


# ---- Derived quantities -----------------------------------------------------------------------------
@dataclass(frozen=True)
class DerivedMaps:
    """Result of :func:`derived`: float32 (H, W) maps computed by libpolvis (polvis_derive_maps) from the
    reduced vector of each pixel, in the frame of spec 2.2 with the handedness rule applied (spec 2.5).

    NaN marks an undefined value: every map is NaN for an invalid pixel (spec 5.1: S0 <= 0, or a
    non-finite S0..S3 or P); ``aolp`` also where L = 0 (no linear part) and ``ellipticity`` where P = 0.
    """
    dop: np.ndarray          #: P / S0, not clamped (> 1 for pixels flagged 'dop'); spec 5.3
    dolp: np.ndarray         #: L / S0
    docp: np.ndarray         #: |S3| / S0
    aolp: np.ndarray         #: degrees in (-90, 90], 1/2 atan2(S2, S1), counter-clockwise from right, y up
    ellipticity: np.ndarray  #: degrees in [-45, 45], chi = 1/2 atan2(S3, L) = 1/2 asin(S3/P), > 0 right
    cause: np.ndarray        #: uint8 sanity cause per pixel (spec R12), indices into SANITY_CAUSES
    layout: Layout
    reduction: str           #: the recorded reduction text, e.g. "mean"


def derived(stokes: StokesInput, reduction: Reduction = "mean", layout: Optional[str] = None,
            wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
            layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
            chromaticities: Optional[Sequence[float]] = None,
            channel_names: Optional[Sequence[str]] = None) -> DerivedMaps:
    """Per-pixel DOP, DoLP, DoCP, angle of linear polarisation, ellipticity angle and sanity cause.

    Takes every input :func:`visualise` takes (arrays, dicts, ``mi.Bitmap``, tensors with
    ``channel_names=``). The image is reduced by the library (spec R5, with the handedness sign on S3)
    in bands of rows, and ``polvis_derive_maps`` computes the maps from each reduced vector; see
    :class:`DerivedMaps` for the definitions and where values are NaN.
    """
    b = _Bound(stokes, layout, wavelengths, channels, layer, reduction, handedness, chromaticities,
               channel_names)
    try:
        h, w = b.height, b.width
        maps = [np.empty((h, w), dtype=np.float32) for _ in range(5)]
        cause = np.empty((h, w), dtype=np.uint8)
        if w and h:
            scratch = np.empty((min(h, _ROWS_PER_BAND), w, _lib.REDUCED_STRIDE), dtype=np.float64)
            fp = POINTER(c_float)
            for y0 in range(0, h, _ROWS_PER_BAND):
                y1 = min(h, y0 + _ROWS_PER_BAND)
                _check(lib().polvis_reduce(b.layout.ptr, b.band(y0), b.count, w, y1 - y0,
                                           scratch.ctypes.data_as(POINTER(c_double)),
                                           cause[y0:y1].ctypes.data_as(POINTER(c_uint8))))
                outs = [ctypes.cast(m.ctypes.data + y0 * w * 4, fp) for m in maps]
                _check(lib().polvis_derive_maps(scratch.ctypes.data_as(POINTER(c_double)), (y1 - y0) * w,
                                                *outs))
        info = b.layout.info()
        return DerivedMaps(dop=maps[0], dolp=maps[1], docp=maps[2], aolp=maps[3], ellipticity=maps[4],
                           cause=cause, layout=info, reduction=info.reduction)
    finally:
        b.close()


# ---- Polariser simulation and intensity (spec 1.1, section 16) -----------------------------------------
_FILTER_RE = re.compile(r"^linear:(%s)$" % _NUMBER)


def parse_filter(spec: Any) -> Tuple[int, float]:
    """'linear:DEG', 'circular:right', 'circular:left' or 'none' -> (POLVIS_FILTER_*, angle in degrees)."""
    if not isinstance(spec, str):
        raise TypeError("polvis: filter must be a str such as 'linear:45' or 'circular:right'; got %r" % (spec,))
    if spec == "none":
        return _lib.FILTER_NONE, 0.0
    if spec == "circular:right":
        return _lib.FILTER_CIRCULAR_RIGHT, 0.0
    if spec == "circular:left":
        return _lib.FILTER_CIRCULAR_LEFT, 0.0
    m = _FILTER_RE.match(spec)
    if m and math.isfinite(float(m.group(1))):
        return _lib.FILTER_LINEAR, float(m.group(1))
    raise ValueError("polvis: unknown filter %r; expected linear:DEG, circular:right, circular:left or none"
                     % (spec,))


def polariser(stokes: StokesInput, filter: str = "linear:0", exposure: Exposure = 1.0,
              layout: Optional[str] = None, wavelengths: Optional[Sequence[float]] = None,
              handedness: Optional[str] = None, *, layer: Optional[str] = None,
              channels: Optional[Sequence[str]] = None, chromaticities: Optional[Sequence[float]] = None,
              channel_names: Optional[Sequence[str]] = None) -> np.ndarray:
    """The image seen through an ideal filter (spec 1.1, section 16) as uint8 (H, W, 3) sRGB.

    filter: 'linear:DEG' (DEG counter-clockwise from image right, y up: I = (S0 + S1 cos 2θ + S2 sin 2θ)/2),
    'circular:right' ((S0 + S3)/2), 'circular:left' ((S0 - S3)/2) or 'none' (the intensity image, S0).
    Computed per channel: RGB per channel, XYZ and spectral in colour (16.5, 16.6), mono/generic grey;
    out = sRGB8(clamp01(k * I)). ``exposure='auto'`` is the k of the plots (spec 9.5). Takes every input
    :func:`visualise` takes; the reduction is not used.
    """
    f, angle = parse_filter(filter)
    k = _exposure(exposure)
    b = _Bound(stokes, layout, wavelengths, channels, layer, "mean", handedness, chromaticities, channel_names)
    try:
        if k is None:
            k = _auto_exposure(b)
        params = _lib.FilterParams()
        _check(lib().polvis_filter_params_init_size(byref(params), ctypes.sizeof(params)))
        params.filter, params.angle_deg, params.exposure = f, angle, k
        out = np.empty((b.height, b.width, 3), dtype=np.uint8)
        if b.width and b.height:
            _check(lib().polvis_filter_render(b.layout.ptr, byref(params), b.planes, b.count, b.width,
                                              b.height, out.ctypes.data_as(POINTER(c_uint8)), 3 * b.width))
        return out
    finally:
        b.close()


def intensity(stokes: StokesInput, exposure: Exposure = 1.0, **kwargs: Any) -> np.ndarray:
    """The unfiltered image k*S0 per channel (spec 1.1, 16.3), as :func:`polariser` with filter 'none'."""
    return polariser(stokes, "none", exposure, **kwargs)


# ---- Wavelength spread and glyphs (spec 1.1, sections 19 and 20) ---------------------------------------
SPREAD_MODES: Tuple[str, ...] = ("dop-spread", "aolp-spread")


def spread(stokes: StokesInput, reduction: Reduction = "mean", layout: Optional[str] = None,
           wavelengths: Optional[Sequence[float]] = None, handedness: Optional[str] = None, *,
           layer: Optional[str] = None, channels: Optional[Sequence[str]] = None,
           chromaticities: Optional[Sequence[float]] = None,
           channel_names: Optional[Sequence[str]] = None) -> np.ndarray:
    """The wavelength spread per pixel (spec 1.1, 19.2-19.3) as float64 (H, W, 2): the DOP spread (max - min
    of min(DOP_i, 1) over the valid channels of non-zero reduction weight) and the AoLP spread (one minus
    the DoLP- and weight-weighted doubled-angle resultant, in [0, 1]). Arguments as for :func:`visualise`."""
    b = _Bound(stokes, layout, wavelengths, channels, layer, reduction, handedness, chromaticities,
               channel_names)
    try:
        out = np.zeros((b.height, b.width, 2), dtype=np.float64)
        if b.width and b.height:
            for y0 in range(0, b.height, _ROWS_PER_BAND):
                y1 = min(b.height, y0 + _ROWS_PER_BAND)
                _check(lib().polvis_spread(b.layout.ptr, b.band(y0), b.count, b.width, y1 - y0,
                                           out[y0:y1].ctypes.data_as(POINTER(c_double))))
        return out
    finally:
        b.close()


def spread_plot(stokes: StokesInput, which: str = "dop-spread", overlay: str = "none",
                exposure: Exposure = 1.0, **kwargs: Any) -> np.ndarray:
    """The spread plot of 19.4 as uint8 (H, W, 3): 'dop-spread' (the DOP plot of (1, DOPspread, 0, 0)) or
    'aolp-spread' (the s2 plot of (1, 0, -AoLPspread, 0), blue), with the pixel's grey, in any overlay."""
    if which not in SPREAD_MODES:
        raise ValueError("polvis: unknown spread plot %r; expected one of %s" % (which, ", ".join(SPREAD_MODES)))
    red = reduce(stokes, **kwargs)
    sp = spread(stokes, **kwargs)
    rec = np.zeros_like(red)
    rec[..., 0] = 1.0
    if which == "dop-spread":
        rec[..., 1] = sp[..., 0]
    else:
        rec[..., 2] = -sp[..., 1]
    rec[..., 4] = red[..., 4]
    return shade(rec, None, "dop" if which == "dop-spread" else "s2", overlay, exposure)


def glyphs(stokes: StokesInput, cell: int = 16, line_width: float = 1.0, exposure: Exposure = 1.0,
           **kwargs: Any) -> np.ndarray:
    """The glyph overlay of spec 1.1, section 20, as uint8 (H, W, 3): one polarisation ellipse per whole
    cell of ``cell`` pixels (orientation AoLP, axis ratio tan|chi|, size proportional to DOP, blue right,
    yellow left, white linear) over the grey base, antialiased by 16 samples a pixel (20.5).
    ``exposure='auto'`` is the k of the plots; other arguments as for :func:`reduce`."""
    red = reduce(stokes, **kwargs)
    k = _exposure(exposure)
    if k is None:
        k = float(auto_exposure(stokes, **{n: v for n, v in kwargs.items() if n != "reduction"}))
    params = _lib.GlyphParams()
    _check(lib().polvis_glyph_params_init_size(byref(params), ctypes.sizeof(params)))
    if isinstance(cell, bool) or not isinstance(cell, int):
        raise TypeError("polvis: cell must be an int; got %r" % (cell,))
    params.cell, params.line_width, params.exposure = cell, float(line_width), k
    h, w = red.shape[0], red.shape[1]
    out = np.empty((h, w, 3), dtype=np.uint8)
    if w and h:
        red = np.ascontiguousarray(red, dtype=np.float64)
        _check(lib().polvis_glyphs(byref(params), red.ctypes.data_as(POINTER(c_double)), w, h,
                                   out.ctypes.data_as(POINTER(c_uint8)), 3 * w))
    return out


#: The per-channel sheet (spec 19.1): black pixels between tiles, rows of the label strip above a tile.
SHEET_GUTTER, SHEET_LABEL = 4, 14


def sheet_layout(n: int, width: int, height: int) -> Tuple[int, int, List[Tuple[int, int]]]:
    """The geometry of a per-channel sheet of n tiles of width x height (spec 19.1): (sheet width, sheet
    height, [(x, y) of each tile's label strip]); the plot of tile i lies SHEET_LABEL rows below it."""
    cols = 1
    while cols * cols < n:
        cols += 1
    rows = (n + cols - 1) // cols
    tw, th = width + SHEET_GUTTER, height + SHEET_LABEL + SHEET_GUTTER
    return cols * tw - SHEET_GUTTER, rows * th - SHEET_GUTTER, [((i % cols) * tw, (i // cols) * th) for i in range(n)]


def per_channel(stokes: StokesInput, mode: str = "dop", overlay: str = "none", exposure: Exposure = 1.0, *,
                raw: bool = False, cell: Optional[int] = None, line_width: Optional[float] = None,
                **kwargs: Any) -> np.ndarray:
    """The per-channel sheet of spec 1.1, 19.1, as uint8 (H', W', 3): the plot of ``mode`` (1-5, s1..s3,
    or "glyphs" with ``cell`` and ``line_width``) once per channel of the layout (spec order), each the
    CHANNEL reduction of that channel with one exposure k for all (``'auto'``: the k of the image, which
    does not depend on the reduction), in ceil(sqrt(N)) columns, each under a black label strip of
    SHEET_LABEL rows, SHEET_GUTTER black pixels between tiles. The strips stay black here: their content
    is presentation (polvis-c writes the channel's suffix there) and no conformance output compares it.
    Other arguments as for :func:`reduce`, except ``reduction`` (every channel is shown)."""
    if "reduction" in kwargs and kwargs["reduction"] not in (None, "mean"):
        raise ValueError("polvis: per_channel renders every channel: it takes no reduction")
    kwargs.pop("reduction", None)
    k = _exposure(exposure)
    if k is None:
        k = float(auto_exposure(stokes, **kwargs))
    info = _layout_of(stokes, kwargs)
    tiles = []
    for suffix in info.channels:
        red: Reduction = ("channel", suffix)
        if mode == "glyphs":
            tiles.append(glyphs(stokes, 16 if cell is None else cell, 1.0 if line_width is None else line_width, k,
                                reduction=red, **kwargs))
        else:
            tiles.append(visualise(stokes, mode, overlay, k, red, raw=raw, **kwargs))
    h, w = tiles[0].shape[:2]
    sw, sh, pos = sheet_layout(len(tiles), w, h)
    out = np.zeros((sh, sw, 3), dtype=np.uint8)
    for (x0, y0), t in zip(pos, tiles):
        out[y0 + SHEET_LABEL:y0 + SHEET_LABEL + h, x0:x0 + w] = t
    return out


def _layout_of(stokes: StokesInput, kwargs: Dict[str, Any]) -> Layout:
    b = _Bound(stokes, kwargs.get("layout"), kwargs.get("wavelengths"), kwargs.get("channels"), kwargs.get("layer"),
               "mean", kwargs.get("handedness"), kwargs.get("chromaticities"), kwargs.get("channel_names"))
    try:
        return b.layout.info()
    finally:
        b.close()


# ---- Colour keys ------------------------------------------------------------------------------------
#: The grey g under the overlay keys (as polvis-c draws them): a pixel luminance Y = 0.5 at k = 1.
KEY_GREY = 0.5

_MODE_TITLES = {"dop": "DOP", "top": "TOP", "plane": "plane", "chirality": "chirality", "sanity": "sanity",
                "s1": "S1", "s2": "S2", "s3": "S3"}
_OVERLAY_TITLES = {"none": "stand-alone", "direct": "direct overlay", "luminance": "luminance overlay"}
#: Sanity key swatches, top to bottom: (cause, label), as in polvis-c.
KEY_SANITY_ITEMS: Tuple[Tuple[str, str], ...] = (("dop", "DOP>1"), ("s0-zero", "S0=0"),
                                                  ("s0-negative", "S0<0"), ("nonfinite", "NaN/Inf"),
                                                  ("clean", "ok"))


def _ramp(h: int, top: float, bottom: float) -> np.ndarray:
    """Row values of a vertical ramp, as polvis-c computes them (top row `top`, last row exactly `bottom`)."""
    j = np.arange(h, dtype=np.float64)
    t = j / float(h - 1) if h > 1 else np.zeros(h)
    v = top + (bottom - top) * t
    v[h - 1] = bottom
    return v


def key(mode: str = "dop", overlay: str = "none", size: int = 256, grey: float = KEY_GREY) -> np.ndarray:
    """The colour key (legend) of a mode and composition as a uint8 (rows, columns, 3) sRGB array.

    The colours are the library's (polvis_shade at exposure 1, luminance ``grey`` for the overlay
    keys) of synthetic Stokes states, drawn y up as spec 7.6 asks; the pixels are those of the key area
    that polvis-c draws (``--legend``, ``--all``) for a key of that size. There is no text: no caption,
    tick labels or outline (:func:`polvis.show` adds axis labels). Shapes, with ``size`` >= 2:

    - ``dop``: a ramp ``size`` rows high and max(12, size // 4) wide, DOP 1 (top row) to 0 (bottom) of
      horizontally polarised light, S = (1, DOP, 0, 0);
    - ``chirality``: the same ramp over S3/S0 = +1 (top, right-handed, blue) to -1 (bottom, yellow);
    - ``s1``, ``s2``, ``s3`` (spec 1.1, 17.3): the same ramp over Sj/S0 = +1 (top) to -1 (bottom);
    - ``top``: a ``size`` x ``size`` square, |chi| from 0 (left column, linear) to 45 degrees (right,
      circular), DOP from 1 (top row) to 0; S = (1, DOP cos 2chi, 0, DOP sin 2chi);
    - ``plane``: a disc of radius R = (size - 1) // 2 in a (2R + 1) square (black outside): the pixel at
      angle theta (counter-clockwise from the right, y up) and relative radius r = DoLP has
      S = (1, r cos 2theta, r sin 2theta, 0), so '/' (S2 > 0) is yellow and '\\' blue;
    - ``sanity``: five square swatches of side max(1, size // 5) stacked top to bottom: DOP>1 (magenta),
      S0=0 (cyan), S0<0 (yellow), NaN/Inf (red), ok (the clean pixel: black alone, grey in overlays);
      the labels are in :data:`KEY_SANITY_ITEMS`.
    """
    m = _mode(mode)
    _overlay(overlay)
    if isinstance(size, bool) or not isinstance(size, (int, np.integer)) or not 2 <= size <= 32768:
        raise ValueError("polvis: key size must be an int in 2..32768; got %r" % (size,))
    if isinstance(grey, bool) or not isinstance(grey, (int, float, np.integer, np.floating)) \
            or not math.isfinite(_real(grey, "key grey")):
        raise ValueError("polvis: key grey must be a finite number (clamped to [0, 1]); got %r" % (grey,))
    g = min(max(float(grey), 0.0), 1.0)
    size = int(size)
    causes_arr = None
    mask = None
    ramp_component = {"dop": 1, "chirality": 3, "s1": 1, "s2": 2, "s3": 3}
    if mode in ramp_component:
        bar_w = max(12, size // 4)
        v = _ramp(size, 1.0, 0.0 if mode == "dop" else -1.0)
        rec = np.zeros((size, bar_w, _lib.REDUCED_STRIDE))
        rec[..., 0] = 1.0
        rec[..., ramp_component[mode]] = v[:, np.newaxis]
    elif mode == "top":
        d = np.array([1.0 - j / float(size - 1) for j in range(size)])
        d[size - 1] = 0.0
        deg = math.pi / 180.0
        chi = [45.0 * i / float(size - 1) for i in range(size)]
        c2 = np.array([math.cos(2.0 * x * deg) for x in chi])
        s2 = np.array([math.sin(2.0 * x * deg) for x in chi])
        rec = np.zeros((size, size, _lib.REDUCED_STRIDE))
        rec[..., 0] = 1.0
        rec[..., 1] = d[:, np.newaxis] * c2[np.newaxis, :]
        rec[..., 3] = d[:, np.newaxis] * s2[np.newaxis, :]
    elif mode == "plane":
        radius = (size - 1) // 2
        n = 2 * radius + 1
        dx = np.arange(n, dtype=np.float64)[np.newaxis, :] - float(radius)
        dy = float(radius) - np.arange(n, dtype=np.float64)[:, np.newaxis]   # y up
        dx, dy = np.broadcast_arrays(dx, dy)
        rho2 = dx * dx + dy * dy
        r = np.sqrt(rho2) / (float(radius) + 0.5)
        safe = np.where(rho2 > 0.0, rho2, 1.0)
        rec = np.zeros((n, n, _lib.REDUCED_STRIDE))
        rec[..., 0] = 1.0
        rec[..., 1] = np.where(r > 0.0, r * (dx * dx - dy * dy) / safe, 0.0)
        rec[..., 2] = np.where(r > 0.0, r * (2.0 * dx * dy) / safe, 0.0)
        mask = r > 1.0
    else:  # sanity: the cause decides the colour; the states are representative
        sw = max(1, size // 5)
        rec = np.zeros((5 * sw, sw, _lib.REDUCED_STRIDE))
        rec[..., 0] = 1.0
        causes_arr = np.zeros((5 * sw, sw), dtype=np.uint8)
        for k, (cause, _label) in enumerate(KEY_SANITY_ITEMS):
            causes_arr[k * sw:(k + 1) * sw] = SANITY_CAUSES.index(cause)
    rec[..., 4] = g
    out = shade(rec, causes_arr, _ALL_MODES[m - 1], overlay, 1.0)
    if mask is not None:
        out[mask] = 0
    return out
