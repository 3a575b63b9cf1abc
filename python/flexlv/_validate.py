"""One validation policy for every public entry point of flexlv.

The rules (the same bad value gives the same message from every entry point):

- **Type.** A number is a Python ``int`` or ``float``, a numpy integer or floating scalar, or a
  0-d array of those. Anything else where a number is expected -- ``str``, ``bytes``, ``bool``
  (also ``numpy.bool_``), ``complex``, ``None``, a container -- is a :class:`TypeError` naming the
  parameter. Nothing is converted silently.
- **Counts.** A count (``n_modes``, ``n_elements``, ...) is an integer; an integral float
  (``8.0``, ``numpy.float64(8)``) is accepted as that integer everywhere, a non-integral one
  (``2.5``) is a :class:`TypeError`.
- **Range.** A number outside its range (NaN and infinities included, unless the range says
  otherwise) is a :class:`ValueError` of the form
  ``"<name> = <value> is out of range; allowed: <range>"``, the value quoted compactly by
  :func:`quote` (``1e-300``, ``4.1``, never 300 digits). The ranges themselves are the core's
  (``flexlv._core``): read them there, never retype them.
- **Arrays.** An array of numbers has a real dtype (integer or floating); bool, complex, string
  and object arrays are a :class:`TypeError`; a wrong shape or an entry out of range a
  :class:`ValueError` naming the parameter (and the first offending value).

The API (small and stable; other modules use only these):

``quote(value) -> str``
    A number as ``f"{value:.6g}"``.
``real(name, value, lo=-inf, hi=inf, *, open_lo=False, open_hi=False, allowed=None,
finite=True) -> float``
    A number within ``[lo, hi]`` (open ends as asked); ``finite=False`` lets ``inf`` through
    when ``hi`` is ``inf``.
``count(name, value, lo, hi) -> int``
    An integer within ``[lo, hi]``.
``real_array(name, value, *, ndim=None, shape=None, lo=-inf, hi=inf, allowed=None,
finite=True, scalar=False) -> numpy.ndarray``
    A contiguous float64 copy of an array of numbers, checked (``scalar=True``: a single number
    is accepted as a 1-element array).
``out_of_range(name, value, allowed) -> ValueError``
    The range error, for rules a caller checks itself (e.g. ``n_monitor <= n_modes``).
``instance(name, value, cls)``, ``instances(name, items, cls) -> tuple``
    A flexlv object of class ``cls``, and a sequence of them (a :class:`TypeError` naming
    ``name``, or ``name[i]`` for the entry that is not one).
``regular_file(name, path, max_bytes, *, missing_ok=False)``
    A file to read: a regular file of at most ``max_bytes``, checked without opening it (a
    folder, FIFO or device is a :class:`ValueError` naming ``name`` and the file).

The older names (``as_finite_float``, ``as_int``, ``as_real``, ``as_real_array``,
``as_finite_array``) are the same rules under their former signatures.
"""

from __future__ import annotations

import math
import numbers
import os
import stat
from collections.abc import Sequence

import numpy as np

__all__ = [
    "quote",
    "real",
    "count",
    "real_array",
    "out_of_range",
    "instance",
    "instances",
    "regular_file",
    "as_finite_float",
    "as_int",
    "as_real",
    "as_real_array",
    "as_finite_array",
]


def quote(value) -> str:
    """A number quoted compactly for a message: ``f"{value:.6g}"`` (``1e-300``, ``4.1``)."""
    try:
        return f"{float(value):.6g}"
    except (TypeError, ValueError, OverflowError):
        return repr(value)


def out_of_range(name: str, value, allowed: str) -> ValueError:
    """The range error: ``"<name> = <value> is out of range; allowed: <allowed>"``."""
    return ValueError(f"{name} = {quote(value)} is out of range; allowed: {allowed}")


def _range_text(name: str, lo: float, hi: float, open_lo: bool, open_hi: bool, finite: bool) -> str:
    parts = []
    if lo > -math.inf:
        parts.append(f"{quote(lo)} {'<' if open_lo else '<='} ")
    parts.append(name)
    if hi < math.inf:
        parts.append(f" {'<' if open_hi else '<='} {quote(hi)}")
    text = "".join(parts)
    if lo == -math.inf and hi == math.inf:
        return "finite" if finite else "a number"
    return f"finite, {text}" if finite else text


def _number(name: str, value, allowed: str) -> float:
    """``float(value)`` for a number (type rule of the module docs), any value."""
    if type(value) is float:  # the common case first (the checks below go through the ABCs)
        return value
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        return float(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise TypeError(f"{name} must be a real number ({allowed}), got {value!r}")
    try:
        return float(value)
    except OverflowError:  # a huge int
        return math.copysign(math.inf, value)


def real(
    name: str,
    value,
    lo: float = -math.inf,
    hi: float = math.inf,
    *,
    open_lo: bool = False,
    open_hi: bool = False,
    allowed: str | None = None,
    finite: bool = True,
) -> float:
    """A number within ``[lo, hi]`` (see the module docs).

    Raises
    ------
    TypeError
        For a non-number.
    ValueError
        Out of range (or not finite when ``finite``), naming ``name`` and the range.
    """
    if type(value) is float and lo < value < hi and (value == value):
        if not finite or math.isfinite(value):
            return value
    rng = allowed or _range_text(name, lo, hi, open_lo, open_hi, finite)
    v = _number(name, value, rng)
    ok = not math.isnan(v) and lo <= v <= hi and not (open_lo and v == lo) and not (open_hi and v == hi)
    if finite and not math.isfinite(v):
        ok = False
    if not ok:
        raise out_of_range(name, v, rng)
    return v


def count(name: str, value, lo: int, hi: int) -> int:
    """An integer within ``[lo, hi]``; an integral float is that integer (module docs)."""
    rng = f"{lo} <= {name} <= {hi}"
    if isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be an integer ({rng}), got {value!r}")
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (numbers.Integral, np.integer)):
        v = int(value)
    elif isinstance(value, (float, np.floating)):
        f = float(value)
        if not f.is_integer():
            if math.isfinite(f):
                raise TypeError(f"{name} must be an integer ({rng}), got {quote(f)}")
            raise out_of_range(name, f, rng)
        v = int(f)
    else:
        raise TypeError(f"{name} must be an integer ({rng}), got {value!r}")
    if not lo <= v <= hi:
        raise out_of_range(name, v, rng)
    return v


_OK = object()


def _non_number_in(seq) -> object:
    """The first entry of nested lists/tuples that is not a number (bool, str, complex, None),
    else ``_OK``: numpy would convert a bool or a numeric string inside a list silently."""
    stack = [seq]
    while stack:
        x = stack.pop()
        if isinstance(x, (list, tuple)):
            stack.extend(x)
        elif x is None or isinstance(x, (bool, np.bool_, str, bytes, complex, np.complexfloating)):
            return x
    return _OK


def real_array(
    name: str,
    value,
    *,
    ndim: int | None = None,
    shape: tuple[int, ...] | None = None,
    lo: float = -math.inf,
    hi: float = math.inf,
    allowed: str | None = None,
    finite: bool = True,
    scalar: bool = False,
) -> np.ndarray:
    """A contiguous float64 copy of an array of numbers, checked (module docs); with
    ``scalar=True`` a single number is the array of that one number."""
    if value is None or isinstance(value, (str, bytes, bool, np.bool_, complex)):
        raise TypeError(f"{name} must be an array of real numbers, got {value!r}")
    if isinstance(value, (list, tuple)):
        bad = _non_number_in(value)
        if bad is not _OK:
            raise TypeError(f"{name} must be an array of real numbers, got an entry {bad!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be an array of real numbers: {exc}") from None
    if raw.dtype.kind not in "fiu":
        raise TypeError(f"{name} must be an array of real numbers, got dtype {raw.dtype}")
    a = np.array(raw, dtype=float, copy=True, order="C")
    if scalar and a.ndim == 0:
        a = a.reshape(1)
    if ndim is not None and a.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {a.shape}")
    if shape is not None and a.shape != tuple(shape):
        raise ValueError(f"{name} must have shape {tuple(shape)}, got {a.shape}")
    if a.size:
        bad = np.isnan(a) | (a < lo) | (a > hi)
        if finite:
            bad |= ~np.isfinite(a)
        if bad.any():
            rng = allowed or _range_text(name, lo, hi, False, False, finite)
            first = a.ravel()[int(np.argmax(bad.ravel()))]
            what = "a value out of range" if np.isfinite(first) else "a non-finite value"
            raise ValueError(f"{name} has {what} ({quote(first)}); allowed: {rng}")
    return a


def instance(name: str, value, cls):
    """``value`` if it is a ``cls`` (a flexlv class), else a TypeError naming ``name``."""
    if not isinstance(value, cls):
        raise TypeError(f"{name} must be a flexlv.{cls.__name__}, got {type(value).__name__}")
    return value


def instances(name: str, items, cls) -> tuple:
    """The entries of the sequence ``items`` (not a string), each a ``cls``, as a tuple; else a
    TypeError naming ``name`` (or ``name[i]``, the first entry that is not a ``cls``)."""
    if isinstance(items, (str, bytes)) or not isinstance(items, Sequence):
        raise TypeError(f"{name} must be a list of flexlv.{cls.__name__}, got {type(items).__name__}")
    for i, it in enumerate(items):
        instance(f"{name}[{i}]", it, cls)
    return tuple(items)


def regular_file(name: str, path, max_bytes: int, *, missing_ok: bool = False) -> None:
    """Nothing if ``path`` is a regular file of at most ``max_bytes`` bytes (or, with
    ``missing_ok``, does not exist); else a ValueError naming ``name`` and the file. The file is
    only looked at (``os.stat``), never opened: a folder, a FIFO or a device cannot block."""
    try:
        st = os.stat(path)
    except OSError as exc:
        if missing_ok and isinstance(exc, FileNotFoundError):
            return
        raise ValueError(f"{name}: {path}: cannot read it ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise ValueError(f"{name}: {path} is not a regular file (a folder, FIFO or device is not read)")
    if st.st_size > max_bytes:
        raise ValueError(f"{name}: {path} has {st.st_size} bytes, larger than allowed: at most {max_bytes}")


# -- the former names, the same rules -----------------------------------------------------------
def as_finite_float(
    name: str,
    value,
    lo: float = -math.inf,
    hi: float = math.inf,
    allowed: str | None = None,
    open_lo: bool = False,
    open_hi: bool = False,
) -> float:
    """:func:`real` under its former signature."""
    return real(name, value, lo, hi, open_lo=open_lo, open_hi=open_hi, allowed=allowed)


def as_real(name: str, value, allowed: str = "a real number", error: type[Exception] = TypeError) -> float:
    """A number, any value (NaN and infinities pass, for the caller's range check)."""
    return _number(name, value, allowed)


def as_int(name: str, value, lo: int, hi: int) -> int:
    """:func:`count` under its former name."""
    return count(name, value, lo, hi)


def as_real_array(name: str, value, error: type[Exception] = TypeError) -> np.ndarray:
    """:func:`real_array` without range checks (NaN and infinities pass)."""
    return real_array(name, value, finite=False)


def as_finite_array(
    name: str,
    value,
    ndim: int | None = None,
    lo: float = -math.inf,
    hi: float = math.inf,
    allowed: str | None = None,
) -> np.ndarray:
    """:func:`real_array` under its former signature."""
    return real_array(name, value, ndim=ndim, lo=lo, hi=hi, allowed=allowed)
