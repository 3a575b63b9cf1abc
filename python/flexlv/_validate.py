"""Input validation shared by the public API: every error names the parameter and its range."""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["as_finite_float", "as_int", "as_finite_array", "as_real", "as_real_array"]


def as_finite_float(
    name: str,
    value,
    lo: float = -math.inf,
    hi: float = math.inf,
    allowed: str | None = None,
    open_lo: bool = False,
    open_hi: bool = False,
) -> float:
    """``float(value)`` after checking it is a finite real number within ``[lo, hi]``.

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed range.
    """
    if type(value) is float and lo < value < hi:  # the common case, without building a message
        return value
    rng = allowed or f"{lo} {'<' if open_lo else '<='} {name} {'<' if open_hi else '<='} {hi}"
    v = as_real(name, value, rng, ValueError)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {v} is not finite; allowed: {rng}")
    if v < lo or v > hi or (open_lo and v == lo) or (open_hi and v == hi):
        raise ValueError(f"{name} = {v} is out of range; allowed: {rng}")
    return v


def as_real(name: str, value, allowed: str = "a real number", error: type[Exception] = TypeError) -> float:
    """``float(value)`` for a real number (bool, str, bytes, complex and containers are rejected
    with a TypeError naming ``name``; NaN and infinities pass, for the caller's range check)."""
    if type(value) is float:  # the common case first (the checks below go through the ABCs)
        return value
    if isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "fiu":
        return float(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise error(f"{name} must be a real number ({allowed}), got {value!r}")
    try:
        return float(value)
    except OverflowError:
        return math.copysign(math.inf, value)


def as_int(name: str, value, lo: int, hi: int) -> int:
    """``int(value)`` for an integral ``value`` with ``lo <= value <= hi``."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be an integer ({lo} <= {name} <= {hi}), got {value!r}")
    if isinstance(value, (numbers.Integral, np.integer)):
        v = int(value)
    elif isinstance(value, (float, np.floating)) and math.isfinite(value) and float(value).is_integer():
        v = int(value)
    else:
        raise ValueError(f"{name} must be an integer ({lo} <= {name} <= {hi}), got {value!r}")
    if not lo <= v <= hi:
        raise ValueError(f"{name} = {v} is out of range; allowed: {lo} <= {name} <= {hi}")
    return v


def as_real_array(name: str, value, error: type[Exception] = TypeError) -> np.ndarray:
    """A float64 copy of an array of real numbers; bool, string, bytes, complex, object and
    ragged input are rejected with a TypeError naming ``name`` (no silent conversion)."""
    if isinstance(value, (str, bytes)) or value is None or isinstance(value, (bool, np.bool_)):
        raise error(f"{name} must be an array of real numbers, got {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise error(f"{name} must be an array of real numbers: {exc}") from None
    if raw.dtype.kind not in "fiu":
        raise error(f"{name} must be an array of real numbers, got dtype {raw.dtype}")
    return np.array(raw, dtype=float, copy=True)


def as_finite_array(
    name: str,
    value,
    ndim: int | None = None,
    lo: float = -math.inf,
    hi: float = math.inf,
    allowed: str | None = None,
) -> np.ndarray:
    """A contiguous float64 copy of ``value`` after checking shape, finiteness and range."""
    a = as_real_array(name, value, ValueError)
    if ndim is not None and a.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {a.shape}")
    rng = allowed or f"{lo} <= {name} <= {hi}"
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains non-finite values; allowed: {rng}")
    if a.size and (a.min() < lo or a.max() > hi):
        raise ValueError(f"{name} has values out of range [{a.min()}, {a.max()}]; allowed: {rng}")
    return np.ascontiguousarray(a)
