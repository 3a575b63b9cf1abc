"""Type checks of the loop's public parameters: a number is a real number (not a bool, a string or a
complex), an integer is an integer. Ranges are the core's (``flexlv._core.LoopConfig`` validates
them, naming the parameter); a range that only the Python API has is checked here, once."""

from __future__ import annotations

import math
import numbers

import numpy as np

from flexlv import _validate

__all__ = ["real", "integer", "optional_real", "flag", "axes", "finish_axes"]


def real(
    name: str,
    value,
    *,
    allowed: str,
    lo: float = -math.inf,
    hi: float = math.inf,
    allow_inf: bool = False,
    open_lo: bool = False,
    open_hi: bool = False,
) -> float:
    """:func:`flexlv._validate.real` with the range's text always given: ``float(value)`` for a
    real, non-NaN number (finite unless ``allow_inf``) in ``[lo, hi]``.

    Raises
    ------
    TypeError
        ``value`` is a bool, a string, a complex or not a number; the message names ``name``.
    ValueError
        NaN, infinite (unless allowed) or out of ``[lo, hi]``; the message names ``name`` and
        ``allowed``.
    """
    return _validate.real(
        name, value, lo, hi, open_lo=open_lo, open_hi=open_hi, allowed=allowed, finite=not allow_inf
    )


def optional_real(name: str, value, **kw) -> float | None:
    """``None`` or :func:`real`."""
    return None if value is None else real(name, value, **kw)


def integer(name: str, value, lo: int, hi: int) -> int:
    """``int(value)`` for an integer (not a bool, not a float) with ``lo <= value <= hi``."""
    allowed = f"integer {lo} <= {name} <= {hi}"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer ({allowed}), got {type(value).__name__} {value!r}")
    v = int(value)
    if not lo <= v <= hi:
        raise ValueError(f"{name} = {v} is out of range; allowed: {allowed}")
    return v


def flag(name: str, value) -> bool:
    """A bool (``True``/``False``) and nothing else."""
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {type(value).__name__} {value!r}")
    return bool(value)


def axes(ax, n: int, new):
    """``ax`` checked as ``n`` matplotlib axes (one ``Axes`` for ``n = 1``, else a sequence of
    ``n``), or ``new()`` when ``ax`` is None. Anything else is a TypeError naming ``ax``."""
    if ax is None:
        return new()
    from matplotlib.axes import Axes

    if n == 1:
        if not isinstance(ax, Axes):
            raise TypeError(f"ax must be a matplotlib Axes or None, got {type(ax).__name__} {ax!r}")
        return ax
    try:
        items = list(np.ravel(np.asarray(ax, dtype=object)))
    except TypeError:
        items = []
    if len(items) != n or not all(isinstance(a, Axes) for a in items):
        raise TypeError(
            f"ax must be {n} matplotlib Axes (a sequence, as plt.subplots({n}) returns) or None, "
            f"got {type(ax).__name__} {ax!r}"
        )
    return items


def finish_axes(ax, xlabel: str, legend=None, **legend_kw):
    """The stacked charts ``ax`` (sharing their x axis) finished and returned: ``xlabel`` under
    the last one, a light grid on each, a legend (``legend_kw``) on each of ``legend`` (default:
    every one)."""
    ax[-1].set_xlabel(xlabel)
    for a in ax:
        a.grid(True, alpha=0.3)
    for a in ax if legend is None else legend:
        a.legend(**legend_kw)
    return ax
