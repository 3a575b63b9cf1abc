"""Stability maps over the joint design space (paper §4.1, Figs. 4-10).

:func:`stability_map` computes the critical follower force ``P0cr`` (and its kind, the meeting
modes and the frequency at ``P0cr``) on the full grid ``l1 x kr x ks``. Every entry is exactly
what :meth:`flexlv.RitzModel.critical_force` returns for that configuration (same core routine).

The grid is cut into chunks of consecutive configurations (C order over ``(l1, kr, ks)``). Each
chunk runs in parallel inside the Rust core (rayon, GIL released); with ``executor=`` the chunks go
to any :class:`concurrent.futures.Executor` instead — Dask distributed (a ``Client``, its
``get_executor()`` or a scheduler address) is the supported cluster engine. Finished chunks are
appended to a checkpoint file, so an interrupted sweep rerun with the same arguments computes only
what is missing. The chunking, executors, checkpoint and Ctrl-C handling are :mod:`flexlv._work`,
shared with :func:`flexlv.vehicle_stability_map` and :func:`flexlv.dispersions`.

Examples
--------
>>> import numpy as np, flexlv
>>> m = flexlv.stability_map(l1=[0.2, 0.8], kr=np.logspace(0, 4, 9), ks=np.logspace(2, 4, 5))
>>> m.p0cr.shape
(2, 9, 5)
>>> m.counts(0)                                              # doctest: +SKIP
{'flutter 1-2': 42, 'divergence': 3}
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import logging
import math
import numbers
import os
import zipfile
import zlib
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import flexlv
from flexlv import _core
from flexlv._progress import check_progress
from flexlv._validate import as_finite_float, as_int, as_real_array
from flexlv._work import (
    CHUNK_SECONDS,
    DEFAULT_CHUNK_SIZE,
    GridWork,
    check_checkpoint,
    check_executor,
    run_grid,
)
from flexlv.maps._plot import TYPE_ORDER as _TYPE_ORDER  # matplotlib is imported lazily there
from flexlv.structure.beam import (
    CriticalForce,
    FrequencySweep,
    JointedBeam,
    _monitored,
    critical_force_points,
)

__all__ = [
    "StabilityMap",
    "MapConvergence",
    "stability_map",
    "frequency_sweep",
    "check_map_arguments",
    "compute_chunk",
    "KIND_FLUTTER",
    "KIND_DIVERGENCE",
    "KIND_NONE",
    "KIND_FAILED",
    "KIND_NAMES",
    "MAX_CONFIGURATIONS",
    "CHUNK_SECONDS",
    "DEFAULT_CHUNK_SIZE",
]

log = logging.getLogger(__name__)

# the outcome codes and their names, as the core defines them
KIND_FLUTTER: int = _core.CODE_FLUTTER
KIND_DIVERGENCE: int = _core.CODE_DIVERGENCE
KIND_NONE: int = _core.CODE_NONE  # no instability up to p0_max (p0cr = inf): a result
KIND_FAILED: int = _core.CODE_FAILED  # the solve failed (p0cr = inf), the reason in `.error`
KIND_NAMES: dict[int, str] = dict(_core.OUTCOMES)
#: Most configurations of one map (the core's batch bound).
MAX_CONFIGURATIONS: int = _core.MAX_BATCH
#: Longest failure reason kept per configuration (characters).
MAX_REASON = 400

# the per-point arrays of a chunk (checkpoint records hold exactly these)
_DTYPES = {"p0": "f8", "kind": "i1", "mode_a": "i2", "mode_b": "i2", "frequency": "f8"}
_FIELD_DTYPES = {**_DTYPES, "error": "U"}
_FILL = {"p0": np.nan, "kind": KIND_NONE, "mode_a": 0, "mode_b": 0, "frequency": np.nan, "error": ""}


# ----------------------------------------------------------------------------------------------
# validation
# ----------------------------------------------------------------------------------------------
def _axis(name: str, values) -> np.ndarray:
    a = as_real_array(name, values)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty; needs at least one value")
    if a.size > MAX_CONFIGURATIONS:
        raise ValueError(f"{name} has {a.size} values; allowed: at most {MAX_CONFIGURATIONS}")
    return np.ascontiguousarray(a)


def _axes(l1, kr, ks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three axes, every value checked by the core's own rule (the same message as
    :class:`flexlv.JointedBeam`)."""
    a1, ar, as_ = _axis("l1", l1), _axis("kr", kr), _axis("ks", ks)
    ok_l1, ok_k = 0.5, 1.0
    for v in np.unique(a1):
        _core.JointedBeam(float(v), ok_k, ok_k)
    for v in np.unique(ar):
        _core.JointedBeam(ok_l1, float(v), ok_k)
    for v in np.unique(as_):
        _core.JointedBeam(ok_l1, ok_k, float(v))
    return a1, ar, as_


def check_map_arguments(l1, kr, ks, n_modes=8, n_monitor=_core.DEFAULT_N_MONITOR, chunk_size=None):
    """Validated ``(l1, kr, ks, n_modes, n_monitor, chunk_size)`` of :func:`stability_map`.

    Raises
    ------
    ValueError, TypeError
        Naming the parameter and its allowed range.
    """
    a1, ar, as_ = _axes(l1, kr, ks)
    n = as_int("n_modes", n_modes, 1, _core.MAX_MODES)
    nm = _monitored(n_monitor, n)
    cs = None if chunk_size is None else as_int("chunk_size", chunk_size, 1, MAX_CONFIGURATIONS)
    total = a1.size * ar.size * as_.size
    if total > MAX_CONFIGURATIONS:
        raise ValueError(
            f"l1, kr, ks: the grid has {total} configurations; allowed: at most {MAX_CONFIGURATIONS} per map"
        )
    return a1, ar, as_, n, nm, cs


def _map_key(l1, kr, ks, n_modes: int, n_monitor: int) -> str:
    h = hashlib.sha256()
    for a in (l1, kr, ks):
        h.update(np.asarray(a, dtype="<f8").tobytes())
        h.update(b"|")
    p0_max, rel_tol = _core.DEFAULT_P0_MAX, _core.DEFAULT_REL_TOL
    h.update(f"{n_modes}|{n_monitor}|{p0_max!r}|{rel_tol!r}|{flexlv.__version__}".encode())
    return h.hexdigest()


def _record_values_problem(arrays: dict, n_modes: int) -> str | None:
    """Why a checkpoint record's values cannot be used (its shapes and dtypes are checked by
    :func:`flexlv._work.run_grid`)."""
    if not np.isin(arrays["kind"], list(KIND_NAMES)).all():
        return "unknown outcome codes"
    for m in ("mode_a", "mode_b"):
        if arrays[m].min() < 0 or arrays[m].max() > n_modes:
            return f"{m!r} outside 0..{n_modes}"
    return None


# ----------------------------------------------------------------------------------------------
# the unit of work (module level so that it pickles for process pools and Dask)
# ----------------------------------------------------------------------------------------------
def compute_chunk(l1: np.ndarray, kr: np.ndarray, ks: np.ndarray, n_modes: int, n_monitor: int) -> dict:
    """P0cr of the configurations ``(l1[i], kr[i], ks[i])``: one call of the parallel core.

    Returns the arrays of :func:`flexlv.critical_force_points` as a dict of plain arrays (it
    travels to and from executors), with ``error`` as a unicode array (``""`` where the
    configuration has a result; a failed configuration has code ``KIND_FAILED`` and its reason).
    Safe in forked child processes.
    """
    r = critical_force_points(l1, kr, ks, n_modes=n_modes, n_monitor=n_monitor)
    out = {k: np.array(getattr(r, k), dtype=_DTYPES[k]) for k in _DTYPES}
    out["error"] = np.array([e[:MAX_REASON] for e in r.error], dtype=str)
    return out


# ----------------------------------------------------------------------------------------------
# the public entry point
# ----------------------------------------------------------------------------------------------
def stability_map(
    l1,
    kr,
    ks,
    n_modes: int = 8,
    n_monitor: int = _core.DEFAULT_N_MONITOR,
    executor: cf.Executor | str | None = None,
    progress="auto",
    checkpoint=None,
    chunk_size: int | None = None,
) -> StabilityMap:
    """Critical follower force on the full grid ``l1 x kr x ks`` (paper §4.1, Figs. 7-10).

    Parameters
    ----------
    l1 : array_like, 1-D
        Joint positions from the nose, ``0.01 <= l1 <= 0.99`` (``_core.MIN_L1``).
    kr, ks : array_like, 1-D
        Rotational and shear joint stiffnesses, ``1e-6 <= k <= 1e12`` (the core's
        ``MIN_STIFFNESS``, ``MAX_STIFFNESS``; usually log-spaced). At most
        ``MAX_CONFIGURATIONS`` configurations in all.
    n_modes : int, optional
        Ritz modes N (paper: 8), ``1 <= n_modes <= MAX_MODES`` (100).
    n_monitor : int, optional
        Monitored frequencies (paper: 4), ``1 <= n_monitor <= n_modes``.
    executor : concurrent.futures.Executor, distributed.Client or str, optional
        Where the chunks run. ``None`` (default): in this process, each chunk parallel in the
        Rust core. Any executor with ``submit`` works (thread/process pools,
        ``distributed.Client(...).get_executor()``), as do a ``distributed.Client`` and a Dask
        scheduler address ``"tcp://host:port"`` (a client opened and closed by this call); flexlv
        must be importable on the workers. A scheduler that does not answer, or a cluster with no
        worker, within ``flexlv._work.CLUSTER_TIMEOUT`` s raises ``TimeoutError``.
    progress : bool, "auto" or callable, optional
        A tqdm bar (``True``; ``"auto"``: only when stderr is a terminal), nothing (``False``),
        or a callable ``progress(n_done, n_total)`` called after each finished chunk (counts in
        configurations; an exception it raises interrupts the sweep like Ctrl-C would).
    checkpoint : path-like, optional
        File to which every finished chunk is appended. If it exists and was written for the
        same arguments, its chunks are reused and only the missing ones are computed; a file
        written for other arguments raises ``ValueError``. The file is kept afterwards.
    chunk_size : int, optional
        Configurations per chunk, ``1 <= chunk_size``. Default: with an executor 256; in this
        process the chunks adapt to last about ``CHUNK_SECONDS`` so that Ctrl-C stops the sweep
        within a fraction of a second, keeping (and checkpointing) every finished chunk.

    Returns
    -------
    StabilityMap
        Stable up to ``p0_max`` is the outcome "none" (``p0cr = inf``); a configuration whose
        solve failed is "failed" with its reason in ``error``, counted in :meth:`StabilityMap.summary`
        and drawn apart on the plots.

    Raises
    ------
    ValueError, TypeError
        Bad axes (not 1-D, empty, non-finite, out of the core's range) or options, before any
        work starts and before the checkpoint file is created.
    TimeoutError
        A Dask scheduler that does not answer, or a cluster with no worker (see ``executor``),
        before the checkpoint file is opened.
    KeyboardInterrupt
        On Ctrl-C, within a fraction of a second, after every chunk finished by then was
        checkpointed (the running ones are abandoned). Any other exception (a failed executor
        task, a raising ``progress``) is re-raised after the running chunks finished and every
        finished chunk was checkpointed.
    """
    a1, ar, as_, n, nm, cs = check_map_arguments(l1, kr, ks, n_modes, n_monitor, chunk_size)
    check_executor(executor)
    check_progress(progress)
    ckpt_path = check_checkpoint(checkpoint)  # every argument is checked before the file is touched
    total = a1.size * ar.size * as_.size
    shape = (a1.size, ar.size, as_.size)
    L, R, S = (g.ravel() for g in np.meshgrid(a1, ar, as_, indexing="ij"))

    def arguments(s: int, e: int) -> tuple:
        return L[s:e].copy(), R[s:e].copy(), S[s:e].copy(), n, nm

    work = GridWork(
        compute=compute_chunk,  # looked up now, so that a replaced compute_chunk is used
        arguments=arguments,
        total=total,
        fields=_FIELD_DTYPES,
        fill=_FILL,
        check=lambda arrays: _record_values_problem(arrays, n),
    )
    header = {
        "key": _map_key(a1, ar, as_, n, nm),
        "shape": list(shape),
        "n_modes": n,
        "n_monitor": nm,
        "flexlv_version": flexlv.__version__,
    }
    run = run_grid(
        work,
        executor=executor,
        progress=progress,
        checkpoint=ckpt_path,
        header=header,
        chunk_size=cs,
        max_chunk=DEFAULT_CHUNK_SIZE * 16,
        unit="config",
        desc="stability map",
    )
    out = run.arrays
    errors = out["error"]
    return StabilityMap(
        l1=a1,
        kr=ar,
        ks=as_,
        p0cr=out["p0"].reshape(shape),
        kind_code=out["kind"].reshape(shape),
        modes=np.stack([out["mode_a"], out["mode_b"]], axis=-1).reshape(shape + (2,)),
        frequency=out["frequency"].reshape(shape),
        error=errors.reshape(shape),
        n_modes=n,
        n_monitor=nm,
        resumed=run.resumed,
        computed=run.computed,
        checkpoint_dropped=run.dropped,
    )


# ----------------------------------------------------------------------------------------------
# the result
# ----------------------------------------------------------------------------------------------


# ----------------------------------------------------------------------------------------------
# checks of a map's arrays, and reading a map file without trusting it
# ----------------------------------------------------------------------------------------------
_FORMAT = "flexlv.StabilityMap/1"
#: Largest error-message array a map file may declare (bytes).
MAX_ERROR_BYTES = 2**29


def _map_problem(m) -> str | None:
    """What is inconsistent in a map's arrays (``None`` if nothing)."""
    for name in ("l1", "kr", "ks"):
        a = getattr(m, name)
        if not isinstance(a, np.ndarray) or a.ndim != 1 or a.size == 0 or a.dtype.kind != "f":
            return f"{name} must be a non-empty 1-D float array"
        if not np.all(np.isfinite(a)):
            return f"{name} has non-finite values"
    lo, hi = _core.MIN_STIFFNESS, _core.MAX_STIFFNESS
    if not np.all((m.l1 >= _core.MIN_L1) & (m.l1 <= 1.0 - _core.MIN_L1)):
        return f"l1 has values outside {_core.MIN_L1} <= l1 <= {1.0 - _core.MIN_L1}"
    for name in ("kr", "ks"):
        a = getattr(m, name)
        if not np.all((a >= lo) & (a <= hi)):
            return f"{name} has values outside {lo:g} <= {name} <= {hi:g}"
    shape = (m.l1.size, m.kr.size, m.ks.size)
    if math.prod(shape) > MAX_CONFIGURATIONS:
        return f"the grid has {math.prod(shape)} configurations; allowed: at most {MAX_CONFIGURATIONS}"
    for name, kinds, want in (
        ("p0cr", "f", shape),
        ("kind_code", "iu", shape),
        ("modes", "iu", shape + (2,)),
        ("frequency", "f", shape),
        ("error", "U", shape),
    ):
        a = getattr(m, name)
        if not isinstance(a, np.ndarray) or a.shape != want or a.dtype.kind not in kinds:
            got = a.shape if isinstance(a, np.ndarray) else type(a).__name__
            return f"{name} must be an array of shape {want} (dtype kind {kinds!r}), got {got}"
    for name in ("n_modes", "n_monitor", "resumed", "computed", "checkpoint_dropped"):
        v = getattr(m, name)
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Integral, np.integer)) or v < 0:
            return f"{name} must be a non-negative integer, got {v!r}"
    if not 1 <= m.n_modes <= _core.MAX_MODES:
        return f"n_modes = {m.n_modes} is out of range; allowed: 1 <= n_modes <= {_core.MAX_MODES}"
    if not 1 <= m.n_monitor <= m.n_modes:
        return f"n_monitor = {m.n_monitor} is out of range; allowed: 1 <= n_monitor <= n_modes"
    if isinstance(m.p0_max, (bool, np.bool_)) or not isinstance(m.p0_max, (numbers.Real, np.floating)):
        return f"p0_max must be a real number, got {m.p0_max!r}"
    p0_max = float(m.p0_max)
    if not (math.isfinite(p0_max) and 0.0 < p0_max <= _core.P0_LIMIT):
        return f"p0_max = {p0_max} is out of range; allowed: 0 < p0_max <= {_core.P0_LIMIT:g}"
    codes = m.kind_code
    known = np.isin(codes, list(KIND_NAMES))
    if not known.all():
        return f"kind_code has unknown outcome codes {sorted(set(codes[~known].tolist()))[:5]}; allowed: {KIND_NAMES}"
    found = (codes == KIND_FLUTTER) | (codes == KIND_DIVERGENCE)
    if not np.all(np.isfinite(m.p0cr[found]) & (m.p0cr[found] > 0.0)):
        return "p0cr must be finite and > 0 where an instability was found"
    if not np.all(np.isposinf(m.p0cr[~found])):
        return "p0cr must be inf where the outcome is none or failed"
    if not np.all(np.isfinite(m.frequency)):
        return "frequency has non-finite values"
    if m.modes.min() < 0 or m.modes.max() > m.n_modes:
        return f"modes has values outside 0..n_modes = {m.n_modes}"
    return None


_REQUIRED = {
    "format": ("U", 0),
    "l1": ("f", 1),
    "kr": ("f", 1),
    "ks": ("f", 1),
    "p0cr": ("f", 3),
    "kind_code": ("iu", 3),
    "modes": ("iu", 4),
    "frequency": ("f", 3),
    "error": ("U", 3),
    "n_modes": ("iu", 0),
    "n_monitor": ("iu", 0),
}
_OPTIONAL = {"p0_max": ("f", 0), "flexlv_version": ("U", 0)}


def _read_map_file(path: Path) -> dict:
    """The constructor arguments of the map in ``path``; every array header is checked against
    the axes before any array is read (raises ValueError saying what is wrong)."""
    try:
        zf = zipfile.ZipFile(path)
    except (OSError, EOFError, zipfile.BadZipFile, zipfile.LargeZipFile, ValueError) as exc:
        raise ValueError(f"cannot open it as an .npz archive ({exc})") from None
    with zf:
        try:
            headers = {}
            for info in zf.infolist():
                if not info.filename.endswith(".npy"):
                    continue
                name = info.filename[:-4]
                with zf.open(info) as fh:
                    version = np.lib.format.read_magic(fh)
                    if version == (1, 0):
                        shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
                    elif version == (2, 0):
                        shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
                    else:
                        raise ValueError(f"array {name!r} has unsupported .npy version {version}")
                headers[name] = (tuple(shape), np.dtype(dtype), info.file_size)
            missing = [k for k in _REQUIRED if k not in headers]
            if missing:
                raise ValueError(f"missing arrays {missing}")
            for name, (kinds, ndim) in {
                **_REQUIRED,
                **{k: v for k, v in _OPTIONAL.items() if k in headers},
            }.items():
                shape, dtype, _ = headers[name]
                if dtype.kind not in kinds or len(shape) != ndim or dtype.hasobject:
                    raise ValueError(
                        f"array {name!r} has dtype {dtype} and shape {shape}; expected {ndim}-D of kind {kinds!r}"
                    )
            axes = tuple(headers[a][0][0] for a in ("l1", "kr", "ks"))
            total = math.prod(axes)
            if total > MAX_CONFIGURATIONS or 0 in axes:
                raise ValueError(
                    f"the axes declare {total} configurations; allowed: 1 to {MAX_CONFIGURATIONS}"
                )
            for name, want in (
                ("p0cr", axes),
                ("kind_code", axes),
                ("modes", axes + (2,)),
                ("frequency", axes),
                ("error", axes),
            ):
                if headers[name][0] != want:
                    raise ValueError(
                        f"array {name!r} has shape {headers[name][0]}, expected {want} from the axes"
                    )
            for name, (_, dtype, _) in headers.items():
                if dtype.itemsize > 8 and name not in ("error", "format", "flexlv_version"):
                    raise ValueError(f"array {name!r} has dtype {dtype}; expected at most 8 bytes per entry")
                if dtype.kind == "U" and (name != "error" and dtype.itemsize > 4 * 64):
                    raise ValueError(f"array {name!r} is a string of more than 64 characters")
            if total * headers["error"][1].itemsize > MAX_ERROR_BYTES:
                raise ValueError(f"array 'error' would take more than {MAX_ERROR_BYTES} bytes")
            with np.load(path, allow_pickle=False) as z:
                raw = {k: z[k] for k in headers if k in _REQUIRED or k in _OPTIONAL}
        except (OSError, EOFError, KeyError, zipfile.BadZipFile, zlib.error, RuntimeError) as exc:
            raise ValueError(f"damaged archive ({type(exc).__name__}: {exc})") from None
    if str(raw["format"]) != _FORMAT:
        raise ValueError(f"format is {str(raw['format'])!r}, expected {_FORMAT!r}")
    out = {
        "l1": raw["l1"].astype(float),
        "kr": raw["kr"].astype(float),
        "ks": raw["ks"].astype(float),
        "p0cr": raw["p0cr"].astype(float),
        "kind_code": raw["kind_code"].astype(np.int8)
        if np.all(np.abs(raw["kind_code"]) < 128)
        else raw["kind_code"],
        "modes": raw["modes"],
        "frequency": raw["frequency"].astype(float),
        "error": raw["error"],
        "n_modes": int(raw["n_modes"]),
        "n_monitor": int(raw["n_monitor"]),
    }
    if "p0_max" in raw:
        out["p0_max"] = float(raw["p0_max"])
    return out


@dataclass(frozen=True, repr=False)
class StabilityMap:
    """Critical follower force on a grid ``l1 x kr x ks``.

    Attributes
    ----------
    l1, kr, ks : ndarray, 1-D
        The axes.
    p0cr : ndarray, shape (len(l1), len(kr), len(ks))
        Critical follower force ``P0cr L^2 / EI`` (``inf`` for "none" and "failed").
    kind_code : ndarray of int8, same shape
        Outcome codes ``KIND_FLUTTER`` (0), ``KIND_DIVERGENCE`` (1), ``KIND_NONE`` (-1: stable up
        to ``p0_max``) or ``KIND_FAILED`` (-2: the solve failed, reason in ``error``).
    modes : ndarray of int, shape (..., 2)
        The meeting modes (1-based); for divergence both entries are the diverging mode.
    frequency : ndarray, same shape as p0cr
        ``omega / omega_1(0)`` at P0cr (0 for divergence, none and failed).
    error : ndarray of str
        The core's message where the solve failed, ``""`` elsewhere.
    n_modes, n_monitor : int
        Ritz modes and monitored frequencies.
    resumed, computed : int
        Configurations read back from a checkpoint, and computed by this call.
    p0_max : float
        The searched range of every configuration was ``0 <= P0 <= p0_max``.
    checkpoint_dropped : int
        Damaged checkpoint records that were dropped (and recomputed) by this call.
    """

    l1: np.ndarray
    kr: np.ndarray
    ks: np.ndarray
    p0cr: np.ndarray
    kind_code: np.ndarray
    modes: np.ndarray
    frequency: np.ndarray
    error: np.ndarray
    n_modes: int
    n_monitor: int
    resumed: int = 0
    computed: int = field(default=0)
    p0_max: float = _core.DEFAULT_P0_MAX
    checkpoint_dropped: int = 0

    def __post_init__(self):
        problem = _map_problem(self)
        if problem is not None:
            raise ValueError(f"StabilityMap: {problem}")

    # -- named views ---------------------------------------------------------------------------
    @property
    def shape(self) -> tuple:
        return self.p0cr.shape

    @property
    def kind(self) -> np.ndarray:
        """``"flutter"``, ``"divergence"``, ``"none"`` or ``"failed"`` per configuration."""
        out = np.empty(self.shape, dtype=object)
        for code, name in KIND_NAMES.items():
            out[self.kind_code == code] = name
        return out.astype(str)

    @property
    def instability(self) -> np.ndarray:
        """Outcome type per configuration: ``"divergence"``, ``"flutter 1-2"``, ..., ``"none"``,
        ``"failed"``."""
        out = np.full(self.shape, "none", dtype=object)
        fl = self.kind_code == KIND_FLUTTER
        a, b = self.modes[..., 0], self.modes[..., 1]
        out[self.kind_code == KIND_DIVERGENCE] = "divergence"
        for lo in (1, 2, 3):
            out[fl & (a == lo) & (b == lo + 1)] = f"flutter {lo}-{lo + 1}"
        out[fl & ~((b == a + 1) & (a >= 1) & (a <= 3))] = "flutter (other)"
        out[self.kind_code == KIND_FAILED] = "failed"
        return out.astype(str)

    @property
    def n_failed(self) -> int:
        """Number of configurations whose solve failed (see ``error``)."""
        return int(np.count_nonzero(self.kind_code == KIND_FAILED))

    def counts(self, l1_index: int | None = None) -> dict:
        """Number of configurations of each outcome type (for one l1, or all), failed included."""
        t = self.instability if l1_index is None else self.instability[self._l1_index(l1_index)]
        c = Counter(t.ravel().tolist())
        return {k: c[k] for k in _TYPE_ORDER if c[k]}

    def summary(self) -> dict:
        """Counts of every outcome over the whole map, the failures with their reasons."""
        reasons = Counter(self.error[self.kind_code == KIND_FAILED].tolist())
        return {
            "configurations": int(self.p0cr.size),
            "counts": self.counts(),
            "failed": self.n_failed,
            "failure_reasons": dict(reasons),
            "p0_max": self.p0_max,
        }

    def _index(self, i, j, k) -> tuple[int, int, int]:
        out = []
        for name, v, size in (("i", i, self.l1.size), ("j", j, self.kr.size), ("k", k, self.ks.size)):
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, (numbers.Integral, np.integer)):
                raise TypeError(f"index {name} must be an integer (-{size} <= {name} < {size}), got {v!r}")
            if not -size <= int(v) < size:
                raise ValueError(
                    f"index {name} = {int(v)} is out of range; allowed: -{size} <= {name} < {size}"
                )
            out.append(int(v) % size)
        return out[0], out[1], out[2]

    def critical(self, i: int, j: int, k: int) -> CriticalForce:
        """The result at grid index ``(i, j, k)`` as a :class:`flexlv.CriticalForce` (kind
        ``"none"`` with ``p0 = inf`` where stable up to ``p0_max``).

        Raises
        ------
        flexlv.ConvergenceError
            Where the solve of that configuration failed (its recorded reason).
        """
        i, j, k = self._index(i, j, k)
        code = int(self.kind_code[i, j, k])
        if code == KIND_FAILED:
            raise flexlv.ConvergenceError(f"configuration {(i, j, k)} failed: {self.error[i, j, k]}")
        return CriticalForce(
            float(self.p0cr[i, j, k]),
            KIND_NAMES[code],
            (int(self.modes[i, j, k, 0]), int(self.modes[i, j, k, 1])),
            float(self.frequency[i, j, k]),
            self.n_modes,
            self.p0_max,
            False,
        )

    def beam(self, i: int, j: int, k: int) -> JointedBeam:
        """The configuration at grid index ``(i, j, k)``."""
        i, j, k = self._index(i, j, k)
        return JointedBeam(self.l1[i], self.kr[j], self.ks[k])

    def _l1_index(self, i) -> int:
        n = self.l1.size
        if isinstance(i, (bool, np.bool_)) or not isinstance(i, (numbers.Integral, np.integer)):
            raise TypeError(f"l1_index must be an integer (-{n} <= l1_index < {n}), got {i!r}")
        i = as_int("l1_index", i, -n, n - 1)
        return i % n

    # -- convergence layer ---------------------------------------------------------------------
    def convergence(self, n_modes: int = 16, **kwargs) -> MapConvergence:
        """The same grid at a higher N and the relative difference (see :class:`MapConvergence`).

        ``kwargs`` go to :func:`stability_map` (executor, progress, checkpoint, chunk_size).
        """
        n_hi = as_int("n_modes", n_modes, self.n_monitor, _core.MAX_MODES)
        high = stability_map(self.l1, self.kr, self.ks, n_modes=n_hi, n_monitor=self.n_monitor, **kwargs)
        return MapConvergence(low=self, high=high)

    # -- persistence ---------------------------------------------------------------------------
    def save(self, path) -> Path:
        """Write the map to ``path`` (``.npz``, no pickles); returns the path written."""
        if not isinstance(path, (str, os.PathLike)) or path == "":
            raise TypeError(f"path must be a file path (str or os.PathLike), got {path!r}")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with open(path, "wb") as f:
            np.savez_compressed(
                f,
                format=np.array(_FORMAT),
                flexlv_version=np.array(flexlv.__version__),
                l1=self.l1,
                kr=self.kr,
                ks=self.ks,
                p0cr=self.p0cr,
                kind_code=self.kind_code.astype(np.int8),
                modes=self.modes.astype(np.int16),
                frequency=self.frequency,
                error=self.error.astype(str),
                n_modes=np.array(self.n_modes),
                n_monitor=np.array(self.n_monitor),
                p0_max=np.array(float(self.p0_max)),
            )
        return path

    @classmethod
    def load(cls, path) -> StabilityMap:
        """Read a map written by :meth:`save`.

        Every array's shape and dtype is read from its header and checked before any data is
        read, so that a small damaged or hostile file cannot make a large allocation.

        Raises
        ------
        ValueError
            Naming the file and what is wrong with it.
        TypeError
            If ``path`` is not a path.
        """
        if not isinstance(path, (str, os.PathLike)) or path == "":
            raise TypeError(f"path must be a file path (str or os.PathLike), got {path!r}")
        try:
            arrays = _read_map_file(Path(path))
            return cls(**arrays)
        except ValueError as exc:
            raise ValueError(f"path: {path} is not a flexlv stability map (or is damaged): {exc}") from None

    # -- labelled data -------------------------------------------------------------------------
    def to_xarray(self):
        """The map as an :class:`xarray.Dataset` with dims ``(l1, kr, ks)``.

        Variables ``p0cr``, ``kind`` (outcome codes with CF ``flag_values``/``flag_meanings``),
        ``modes`` (extra dim ``mode``: the two meeting modes), ``frequency`` and ``error``; units
        and descriptions as attributes. ``ds.to_netcdf(path)`` writes it (e.g. ``engine="scipy"``).
        """
        import xarray as xr

        dims = ("l1", "kr", "ks")
        codes = sorted(KIND_NAMES)
        coords = {
            "l1": ("l1", self.l1, {"long_name": "joint position from the nose", "units": "L"}),
            "kr": ("kr", self.kr, {"long_name": "rotational joint stiffness", "units": "EI/L"}),
            "ks": ("ks", self.ks, {"long_name": "shear joint stiffness", "units": "EI/L^3"}),
            "mode": ("mode", np.array([1, 2], dtype=np.int16), {"long_name": "first / second mode"}),
        }
        data = {
            "p0cr": (
                dims,
                self.p0cr,
                {
                    "long_name": "critical follower force",
                    "units": "EI/L^2",
                    "description": f"P0cr L^2/EI; inf where none up to p0_max = {self.p0_max:g} or failed",
                },
            ),
            "kind": (
                dims,
                self.kind_code.astype(np.int8),
                {
                    "long_name": "outcome",
                    "flag_values": np.array(codes, dtype=np.int8),
                    "flag_meanings": " ".join(KIND_NAMES[c] for c in codes),
                },
            ),
            "modes": (
                dims + ("mode",),
                self.modes.astype(np.int16),
                {"long_name": "modes involved (1-based)", "description": "0 for none and failed"},
            ),
            "frequency": (
                dims,
                self.frequency,
                {"long_name": "frequency at P0cr", "units": "omega_1(0)", "description": "omega/omega_1(0)"},
            ),
            "error": (dims, self.error.astype(str), {"long_name": "reason of a failed solve"}),
        }
        attrs = {
            "title": "flexlv stability map",
            "n_modes": int(self.n_modes),
            "n_monitor": int(self.n_monitor),
            "p0_max": float(self.p0_max),
            "flexlv_version": flexlv.__version__,
        }
        return xr.Dataset(data, coords=coords, attrs=attrs)

    @classmethod
    def from_xarray(cls, ds) -> StabilityMap:
        """The map of a dataset made by :meth:`to_xarray` (e.g. read back from NetCDF)."""
        try:
            return cls(
                l1=np.asarray(ds["l1"].values, dtype=float),
                kr=np.asarray(ds["kr"].values, dtype=float),
                ks=np.asarray(ds["ks"].values, dtype=float),
                p0cr=np.asarray(ds["p0cr"].values, dtype=float),
                kind_code=np.asarray(ds["kind"].values, dtype=np.int8),
                modes=np.asarray(ds["modes"].values, dtype=np.int16),
                frequency=np.asarray(ds["frequency"].values, dtype=float),
                error=np.asarray(ds["error"].values).astype(str),
                n_modes=int(ds.attrs["n_modes"]),
                n_monitor=int(ds.attrs["n_monitor"]),
                p0_max=float(ds.attrs["p0_max"]),
            )
        except KeyError as exc:
            raise ValueError(f"ds: not a flexlv stability map dataset (missing {exc})") from None

    # -- plots ---------------------------------------------------------------------------------
    def plot(self, l1_index: int | None = None, style: str = "heatmap", ax=None):
        """P0cr over (kr, ks) with the instability type marked (paper Figs. 7-10).

        Parameters
        ----------
        l1_index : int, optional
            One joint position (index into ``l1``); default: one panel per ``l1``.
        style : {"heatmap", "surface"}
            Heat map with hatched type regions and their boundaries, or a 3-D surface over
            ``(log10 kr, log10 ks)`` coloured by instability type.
        ax : matplotlib Axes, optional
            Only with ``l1_index`` (a 3-D axes for ``style="surface"``).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from flexlv.maps import _plot as _maps_plot

        if style not in ("heatmap", "surface"):
            raise ValueError(f"style must be 'heatmap' or 'surface', got {style!r}")
        idx = list(range(self.l1.size)) if l1_index is None else [self._l1_index(l1_index)]
        if ax is not None and len(idx) != 1:
            raise ValueError("ax: pass l1_index as well to draw into a given axes")
        return _maps_plot.map_figure(self, idx, style, ax)

    def __repr__(self) -> str:
        fin = self.p0cr[np.isfinite(self.p0cr)]
        rng = f"[{fin.min():.5g}, {fin.max():.5g}]" if fin.size else "[]"
        failed = f", {self.n_failed} FAILED" if self.n_failed else ""
        lines = [
            f"StabilityMap({self.l1.size} x {self.kr.size} x {self.ks.size} configurations, "
            f"N = {self.n_modes}, n_monitor = {self.n_monitor}, P0cr in {rng}{failed})"
        ]
        for i, l in enumerate(self.l1[:8]):
            c = ", ".join(f"{k}: {v}" for k, v in self.counts(i).items())
            lines.append(f"  l1 = {l:g}: {c}")
        if self.l1.size > 8:
            lines.append(f"  ... ({self.l1.size - 8} more l1 values)")
        return "\n".join(lines)


# ----------------------------------------------------------------------------------------------
# convergence in N
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class MapConvergence:
    """A map at the paper's N beside the same map at a higher N.

    Attributes
    ----------
    low, high : StabilityMap
        Same axes, ``low.n_modes < high.n_modes``.
    """

    low: StabilityMap
    high: StabilityMap

    def __post_init__(self):
        if self.low.shape != self.high.shape or not all(
            np.array_equal(getattr(self.low, a), getattr(self.high, a)) for a in ("l1", "kr", "ks")
        ):
            raise ValueError("low, high: the two maps must have the same axes")

    @property
    def relative_difference(self) -> np.ndarray:
        """``(P0cr(N_low) - P0cr(N_high)) / P0cr(N_high)`` (NaN where either has no result)."""
        lo, hi = self.low.p0cr, self.high.p0cr
        with np.errstate(invalid="ignore", divide="ignore"):
            d = (lo - hi) / hi
        return np.where(np.isfinite(lo) & np.isfinite(hi), d, np.nan)

    @property
    def type_changed(self) -> np.ndarray:
        """True where the instability type (kind or meeting modes) differs between the two N."""
        return self.low.instability != self.high.instability

    def not_converged(self, rtol: float = 0.01) -> np.ndarray:
        """True where ``|relative difference| > rtol`` or the type changed."""
        d = self.relative_difference
        return ~(np.abs(d) <= rtol) | self.type_changed

    def summary(self, rtol: float = 0.01) -> dict:
        """Per l1: the fraction not converged at ``rtol``, max |rel. diff.| and type changes."""
        d = self.relative_difference
        nc = self.not_converged(rtol)
        out = {}
        for i, l in enumerate(self.low.l1):
            out[f"{l:g}"] = {
                "not_converged_fraction": float(nc[i].mean()),
                "max_abs_relative_difference": float(np.nanmax(np.abs(d[i])))
                if np.isfinite(d[i]).any()
                else None,
                "type_changes": int(self.type_changed[i].sum()),
            }
        return out

    def plot(self, rtol: float = 0.01, l1_index: int | None = None):
        """Relative difference map per l1 (percent), with the ``rtol`` contour and type changes.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from flexlv.maps import _plot as _maps_plot

        rtol = as_finite_float("rtol", rtol, 0.0, 1.0, "0 < rtol < 1", open_lo=True, open_hi=True)
        idx = None if l1_index is None else self.low._l1_index(l1_index)
        return _maps_plot.convergence_figure(self, rtol, idx)

    def __repr__(self) -> str:
        d = np.abs(self.relative_difference)
        mx = np.nanmax(d) if np.isfinite(d).any() else float("nan")
        return (
            f"MapConvergence(N = {self.low.n_modes} vs {self.high.n_modes}, {d.size} configurations, "
            f"max |rel. diff.| = {mx:.3g}, not converged at 1%: {int(self.not_converged(0.01).sum())}, "
            f"type changes: {int(self.type_changed.sum())})"
        )


# ----------------------------------------------------------------------------------------------
# one configuration: frequencies versus P0 (Figs. 4-6)
# ----------------------------------------------------------------------------------------------
def frequency_sweep(
    l1: float,
    kr: float,
    ks: float,
    n_modes: int = 8,
    n_monitor: int = _core.DEFAULT_N_MONITOR,
    p0_max: float | None = None,
    n_points: int = 400,
) -> FrequencySweep:
    """Frequencies ``omega / omega_1(0)`` versus P0 for one configuration (paper Figs. 4-6).

    Parameters
    ----------
    l1, kr, ks : float
        The configuration (see :class:`flexlv.JointedBeam`).
    n_modes, n_monitor : int, optional
        Ritz modes and monitored frequencies.
    p0_max : float, optional
        End of the sweep; default ``1.15 * P0cr`` (or 200 if the outcome is "none").
    n_points : int, optional
        Number of forces, ``2 <= n_points <= 100000``.

    Returns
    -------
    FrequencySweep
        With ``critical`` set to the critical force of the configuration; ``.plot()`` draws it.
    """
    model = JointedBeam(l1, kr, ks).ritz(n_modes)
    npts = as_int("n_points", n_points, 2, 100_000)
    nm = as_int("n_monitor", n_monitor, 1, model.n)
    top = None
    if p0_max is not None:
        top = as_finite_float(
            "p0_max", p0_max, 0.0, _core.P0_LIMIT, f"0 < p0_max <= {_core.P0_LIMIT:g}", open_lo=True
        )
    crit = model.critical_force(n_monitor=nm)
    if top is None:
        top = 1.15 * crit.p0 if crit.found else 200.0
    s = model.sweep(np.linspace(0.0, top, npts))
    return FrequencySweep(p0=s.p0, frequencies=s.frequencies, critical=crit)
